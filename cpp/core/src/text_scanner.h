// Internal: a bounds-checked line/token scanner over a byte range, shared by the text readers.
#pragma once
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "formwerk/core/error.h"
#include "formwerk/core/mesh.h"
#include "formwerk/core/repair.h"

namespace formwerk::detail {

class TextScanner {
 public:
  TextScanner(const uint8_t* data, size_t size, std::string filename)
      : p_(reinterpret_cast<const char*>(data)), end_(p_ + size), file_(std::move(filename)) {}

  bool at_end() const { return p_ >= end_; }
  size_t line() const { return line_; }
  const char* pos() const { return p_; }
  void set_pos(const char* p) { p_ = p; }

  // Skips spaces and tabs (not newlines).
  void skip_blanks() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
  }
  // Skips all whitespace including newlines.
  void skip_space() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\n')) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }
  bool at_line_end() {
    skip_blanks();
    return p_ >= end_ || *p_ == '\n';
  }
  void next_line() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
  }
  // The next whitespace-delimited token on this line ("" at line end).
  std::string token() {
    skip_blanks();
    const char* s = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    return std::string(s, p_);
  }
  // The rest of the line, trimmed.
  std::string rest_of_line() {
    skip_blanks();
    const char* s = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    const char* e = p_;
    while (e > s && is_space(e[-1])) --e;
    return std::string(s, e);
  }
  // Parses a number on the current line (use skip_space first to cross lines).
  double number(const char* what) {
    std::string t = token();
    if (t.empty()) fail(std::string("expected ") + what + " but the line ended");
    char* endp = nullptr;
    double v = std::strtod(t.c_str(), &endp);
    if (endp != t.c_str() + t.size()) fail(std::string("expected ") + what + ", found '" + t + "'");
    if (!std::isfinite(v)) fail(std::string(what) + " '" + t + "' is not a finite number");
    return v;
  }
  long long integer(const char* what) {
    std::string t = token();
    if (t.empty()) fail(std::string("expected ") + what + " but the line ended");
    char* endp = nullptr;
    errno = 0;
    long long v = std::strtoll(t.c_str(), &endp, 10);
    if (endp != t.c_str() + t.size()) fail(std::string("expected ") + what + ", found '" + t + "'");
    if (errno == ERANGE) fail(std::string(what) + " '" + t + "' is out of range");
    return v;
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw Error(file_ + ":" + std::to_string(line_) + ": " + message);
  }
  const std::string& filename() const { return file_; }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

 private:
  const char* p_;
  const char* end_;
  std::string file_;
  size_t line_ = 1;
};

// "dir/tree.obj" -> "tree"
inline std::string file_stem(const std::string& filename) {
  size_t slash = filename.find_last_of("/\\");
  std::string base = slash == std::string::npos ? filename : filename.substr(slash + 1);
  size_t dot = base.find_last_of('.');
  if (dot != std::string::npos && dot > 0) base = base.substr(0, dot);
  return base.empty() ? "mesh" : base;
}

// Elements for a file that names none: its connected components, "<stem>_<i>", or just "<stem>"
// when it is a single piece.
inline void default_elements(Mesh& mesh, const std::string& filename) {
  const std::string stem = file_stem(filename);
  if (segment_connected_components(mesh, stem + "_") == 1) mesh.element_names = {stem};
}

}  // namespace formwerk::detail
