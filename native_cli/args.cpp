#include "args.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"

namespace formwerk::cli {

ReadOptions g_read_options;

namespace {

// A number as the user typed it; "0.4pi" for an angle in radians. False when it does not read.
bool read_number(const OptionSpec& o, std::string text, double& out) {
  double factor = 1;
  if (o.unit == "radians" && text.size() > 2 && text.compare(text.size() - 2, 2, "pi") == 0) {
    text.resize(text.size() - 2);
    factor = 3.14159265358979323846;
  }
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end) * factor;
  return !text.empty() && *end == '\0';
}

// The JSON value of a flag's text for its option: numbers as numbers, lists split at commas,
// switches true (false when negated). What does not read stays text, so that the schema's message
// says what was wrong ("--epsilon must be a number, got 'big'").
nlohmann::json json_value(const OptionSpec& o, const std::string& text) {
  switch (o.type) {
    case OptionType::boolean: return !o.negated;
    case OptionType::number:
    case OptionType::integer: {
      double x;
      if (read_number(o, text, x) && std::isfinite(x)) return x;
      return text;
    }
    case OptionType::numbers: {
      nlohmann::json list = nlohmann::json::array();
      size_t start = 0;
      while (start <= text.size()) {
        const size_t end = std::min(text.find(',', start), text.size());
        double x;
        if (!read_number(o, text.substr(start, end - start), x) || !std::isfinite(x)) return text;
        list.push_back(x);
        start = end + 1;
      }
      return list;
    }
    default: return text;
  }
}

const OptionSpec* find_flag(const Command& c, const std::string& flag) {
  for (const OptionSchema* s : c.schemas)
    if (const OptionSpec* o = s->find_flag(flag)) return o;
  return nullptr;
}

}  // namespace

std::string wrap(const std::string& text, size_t indent, size_t width) {
  std::string out, line;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    if (!line.empty() && indent + line.size() + 1 + word.size() > width) {
      out += line + "\n" + std::string(indent, ' ');
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    start = end + 1;
  }
  return out + line;
}

Invocation parse_invocation(const Command& c, int argc, char** argv) {
  Invocation inv;
  inv.command = &c;
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    if (s.size() > 1 && s[0] == '-') {
      // "--param key=value": the keys are the options whose flags are "--param key".
      const bool param = s == "--param";
      const OptionSpec* o = param ? nullptr : find_flag(c, s);
      bool known = o != nullptr;
      for (const OptionSchema* sc : c.schemas)
        for (const OptionSpec& x : sc->options()) known = known || (param && x.flag.rfind("--param ", 0) == 0);
      if (!known) throw Error("unknown option '" + s + "' for formwerk " + c.name + " (see formwerk " + c.name + " --help)");
      bool repeat = false;
      for (const std::string& r : c.repeatable) repeat = repeat || r == s;
      if (!repeat && inv.has(s)) throw Error("option " + s + " is given twice");
      if (o && o->type == OptionType::boolean) {
        inv.sequence.push_back({s, ""});
        continue;
      }
      if (i + 1 >= argc) throw Error("option " + s + " needs a value" + (o && !o->metavar.empty() ? " (" + o->metavar + ")" : ""));
      const std::string value = argv[++i];
      if (param) {
        const std::string key = value.substr(0, value.find('='));
        std::string keys;
        bool found = false;
        for (const OptionSchema* sc : c.schemas)
          for (const OptionSpec& x : sc->options())
            if (x.flag.rfind("--param ", 0) == 0) {
              found = found || x.flag == "--param " + key;
              keys += (keys.empty() ? "" : ", ") + x.key;
            }
        if (!found) throw Error("unknown option '--param " + key + "' for formwerk " + c.name + " (" + keys + ")");
      }
      inv.sequence.push_back({s, value});
    } else {
      inv.positional.push_back(s);
    }
  }
  if (inv.positional.size() < c.min_positional || inv.positional.size() > c.max_positional)
    throw Error(usage_line(c) + " (see formwerk " + c.name + " --help)");
  // Every option is checked before the command does any work or writes anything.
  for (const OptionSchema* sc : c.schemas) inv.values(*sc);
  return inv;
}

OptionValues Invocation::values(const OptionSchema& schema) const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [flag, text] : sequence) {
    if (flag == "--param") {
      const size_t eq = text.find('=');
      if (eq == std::string::npos) throw Error("--param needs key=value, got '" + text + "'");
      if (const OptionSpec* o = schema.find_flag("--param " + text.substr(0, eq))) j[o->key] = json_value(*o, text.substr(eq + 1));
      continue;
    }
    if (const OptionSpec* o = schema.find_flag(flag)) j[o->key] = json_value(*o, text);
  }
  return schema.parse(j, OptionFace::cli);
}

bool Invocation::has(const std::string& flag) const {
  for (const auto& e : sequence)
    if (e.first == flag) return true;
  return false;
}

std::string Invocation::value(const std::string& flag) const {
  std::string v;
  for (const auto& e : sequence)
    if (e.first == flag) v = e.second;
  return v;
}

std::vector<std::string> Invocation::all(const std::string& flag) const {
  std::vector<std::string> v;
  for (const auto& e : sequence)
    if (e.first == flag) v.push_back(e.second);
  return v;
}

std::string Invocation::required(const std::string& flag) const {
  if (!has(flag)) {
    const OptionSpec* o = find_flag(*command, flag);
    throw Error("formwerk " + command->name + " needs " + flag + (o ? " " + o->metavar : "") + " (see formwerk " + command->name + " --help)");
  }
  return value(flag);
}

std::string usage_line(const Command& c) { return "usage: formwerk " + c.name + " " + c.synopsis; }

std::string command_help(const Command& c) {
  std::string out = "formwerk " + c.name + " " + c.synopsis + "\n  " + wrap(c.summary, 2, 100) + "\n";
  // An option several schemas share (--min-feature of each abstraction) is listed once.
  std::vector<std::string> listed;
  for (const OptionSchema* s : c.schemas)
    for (const OptionSpec& o : s->options()) {
      if (!o.cli || o.flag.empty() || std::find(listed.begin(), listed.end(), o.flag) != listed.end()) continue;
      listed.push_back(o.flag);
      out += option_help(o);
    }
  return out;
}

Mesh read_model(const std::string& path, ReadReport* report) {
  ReadReport local;
  Mesh m = read_mesh_file(path, g_read_options, &local);
  for (const std::string& w : local.warnings) std::cerr << "formwerk: warning: " << path << ": " << w << std::endl;
  if (report) *report = std::move(local);
  return m;
}

bool stderr_is_terminal() { return isatty(STDERR_FILENO); }

bool progress_is_shown() {
  const char* env = std::getenv("FORMWERK_PROGRESS");
  if (env && std::string(env) == "1") return true;
  if (env && std::string(env) == "0") return false;
  return stderr_is_terminal();
}

void progress(const std::string& stage) {
  if (progress_is_shown()) std::fprintf(stderr, "formwerk: %s\n", stage.c_str());
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_file_atomically(path, std::vector<uint8_t>(text.begin(), text.end()));
}

}  // namespace formwerk::cli
