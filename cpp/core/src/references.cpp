// How readers open files: the model itself (read_file_bytes) and the files it refers to, which
// resolve among ReadOptions::side_files, then inside ReadOptions::base_dir, never outside it.
#include "references.h"

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include <sys/stat.h>

#include "formwerk/core/error.h"

namespace formwerk {

std::vector<uint8_t> read_file_bytes(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw Error("cannot open '" + path + "' (" + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode)) throw Error("'" + path + "' is a folder, not a file");
  if (!S_ISREG(st.st_mode)) throw Error("'" + path + "' is not a regular file");
  if (size_t(st.st_size) > kMaxInputBytes) throw Error(path + ": the file is larger than 1 GiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open '" + path + "'");
  std::vector<uint8_t> bytes(static_cast<size_t>(st.st_size));
  if (!bytes.empty() && !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
    throw Error("cannot read '" + path + "'");
  return bytes;
}

namespace detail {

std::string normalized_reference(const std::string& uri) {
  if (uri.empty()) return "";
  if (uri[0] == '/' || uri[0] == '\\' || (uri.size() > 1 && uri[1] == ':') || uri.find("://") != std::string::npos)
    return "";
  std::vector<std::string> parts;
  std::string part;
  for (size_t i = 0; i <= uri.size(); ++i) {
    if (i == uri.size() || uri[i] == '/' || uri[i] == '\\') {
      if (part == "..") {
        if (parts.empty()) return "";
        parts.pop_back();
      } else if (!part.empty() && part != ".") {
        parts.push_back(part);
      }
      part.clear();
    } else if (uri[i] == '\0') {
      return "";
    } else {
      part += uri[i];
    }
  }
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "/") + p;
  return out;
}

bool read_reference(const ReadOptions& options, const std::string& uri, std::vector<uint8_t>* bytes,
                    std::string* why) {
  const std::string rel = normalized_reference(uri);
  if (rel.empty()) {
    *why = "'" + uri + "' is not a relative path inside the model's folder";
    return false;
  }
  auto it = options.side_files.find(rel);
  if (it == options.side_files.end()) {
    // Files dropped together lose their folders: match the base name too.
    const std::string base = rel.substr(rel.find_last_of('/') + 1);
    for (auto f = options.side_files.begin(); f != options.side_files.end() && it == options.side_files.end(); ++f) {
      const std::string& k = f->first;
      if (k == base || (k.size() > base.size() && k.compare(k.size() - base.size() - 1, std::string::npos, "/" + base) == 0))
        it = f;
    }
  }
  if (it != options.side_files.end()) {
    *bytes = it->second;
    return true;
  }
  if (options.base_dir.empty()) {
    *why = "'" + rel + "' was not given with the model";
    return false;
  }
  // Symbolic links must not lead outside the folder either.
  char dir_buf[PATH_MAX], file_buf[PATH_MAX];
  const std::string path = options.base_dir + "/" + rel;
  if (!::realpath(options.base_dir.c_str(), dir_buf) || !::realpath(path.c_str(), file_buf)) {
    *why = "'" + rel + "' was not found beside the model";
    return false;
  }
  const std::string dir = std::string(dir_buf) + "/", file = file_buf;
  if (file.compare(0, dir.size(), dir) != 0) {
    *why = "'" + rel + "' leads outside the model's folder";
    return false;
  }
  try {
    *bytes = read_file_bytes(file);
  } catch (const Error& e) {
    *why = e.what();
    return false;
  }
  return true;
}

}  // namespace detail

}  // namespace formwerk
