#include "formwerk/core/options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"

namespace formwerk {
namespace {

// The shortest text that reads back as the same double ("0.01", not "0.0100000000000000002").
std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  if (v == std::floor(v) && std::fabs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string type_name(OptionType t) {
  switch (t) {
    case OptionType::number: return "number";
    case OptionType::integer: return "integer";
    case OptionType::boolean: return "boolean";
    case OptionType::choice: return "choice";
    case OptionType::numbers: return "numbers";
    case OptionType::text: return "text";
    case OptionType::object: return "object";
  }
  return "";
}

std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : sep) + i;
  return s;
}

// What the caller gave, quoted for a message.
std::string shown(const nlohmann::json& v) {
  if (v.is_string()) return "'" + v.get<std::string>() + "'";
  if (v.is_number()) return format_number(v.get<double>());
  if (v.is_array()) {
    std::string s;
    for (const nlohmann::json& e : v) s += (s.empty() ? "" : ",") + shown(e);
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
  }
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

bool bounded_below(const OptionSpec& o) { return std::isfinite(o.min); }
bool bounded_above(const OptionSpec& o) { return std::isfinite(o.max); }

bool in_range(const OptionSpec& o, double v) {
  if (o.min_open ? !(v > o.min) : !(v >= o.min)) return false;
  if (o.max_open ? !(v < o.max) : !(v <= o.max)) return false;
  return true;
}

std::string range_text(const OptionSpec& o) {
  if (bounded_below(o) && bounded_above(o))
    return std::string(o.min_open ? "(" : "[") + format_number(o.min) + ", " + format_number(o.max) + (o.max_open ? ")" : "]");
  if (bounded_below(o)) return std::string(o.min_open ? "> " : ">= ") + format_number(o.min);
  if (bounded_above(o)) return std::string(o.max_open ? "< " : "<= ") + format_number(o.max);
  return "";
}

// A finite number from a JSON value; "NaN", "Infinity" (the JS wrapper's spelling of what JSON
// cannot carry) and anything else that is not a number refuse with the option's name.
double finite_number(const OptionSpec& o, const nlohmann::json& v, OptionFace face) {
  if (v.is_string() && (v == "NaN" || v == "Infinity" || v == "-Infinity"))
    throw Error(o.name(face) + " must be a finite number, got " + v.get<std::string>());
  if (!v.is_number() || v.is_discarded()) throw Error(o.name(face) + " must be " + (o.type == OptionType::integer ? "a whole number" : "a number") + ", got " + shown(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw Error(o.name(face) + " must be a finite number, got " + shown(v));
  return x;
}

void check_number(const OptionSpec& o, double x, OptionFace face, const std::string& shown_value) {
  if (!std::isfinite(x)) throw Error(o.name(face) + " must be a finite number, got " + shown_value);
  const bool whole = o.type != OptionType::integer || x == std::floor(x);
  if (!whole || !in_range(o, x)) throw Error(o.name(face) + " must be " + o.constraint() + ", got " + shown_value);
}

}  // namespace

std::string OptionSpec::constraint() const {
  const std::string r = range_text(*this);
  const std::string u = unit.empty() ? "" : " " + unit;
  switch (type) {
    case OptionType::number:
      if (r.empty()) return "a number" + u;
      return (r[0] == '[' || r[0] == '(' ? "in " + r : "a number " + r) + u;
    case OptionType::integer:
      if (r.empty()) return "a whole number" + u;
      return "a whole number " + (r[0] == '[' || r[0] == '(' ? "in " + r : r) + u;
    case OptionType::boolean: return "true or false";
    case OptionType::choice: return "one of " + join(choices, ", ");
    case OptionType::numbers: {
      std::string n = max_count && min_count == max_count ? std::to_string(min_count) + " numbers"
                      : max_count                         ? std::to_string(min_count) + " to " + std::to_string(max_count) + " numbers"
                                                          : "numbers";
      return n + (r.empty() ? "" : " " + (r[0] == '[' || r[0] == '(' ? "in " + r : r)) + u;
    }
    case OptionType::text: return "text";
    case OptionType::object: return "an object";
  }
  return "";
}

const OptionValues::Value& OptionValues::at(const std::string& key) const {
  auto it = values.find(key);
  if (it == values.end()) throw Error("internal: no option '" + key + "' in this schema");
  return it->second;
}
bool OptionValues::given(const std::string& key) const { return at(key).given; }
double OptionValues::number(const std::string& key) const { return at(key).number; }
long long OptionValues::integer(const std::string& key) const { return (long long)(at(key).number); }
bool OptionValues::boolean(const std::string& key) const { return at(key).number != 0; }
const std::string& OptionValues::text(const std::string& key) const { return at(key).text; }
const std::vector<double>& OptionValues::numbers(const std::string& key) const { return at(key).numbers; }

std::string flag_from_key(const std::string& key) {
  std::string f = "--";
  for (char c : key) {
    if (c >= 'A' && c <= 'Z') {
      f += '-';
      f += char(c - 'A' + 'a');
    } else {
      f += c;
    }
  }
  return f;
}

OptionSpec& OptionSchema::add(const std::string& key, OptionType type) {
  if (find(key)) throw Error("internal: option '" + key + "' declared twice in " + name_);
  OptionSpec o;
  o.key = key;
  o.flag = flag_from_key(key);
  o.type = type;
  options_.push_back(o);
  return options_.back();
}

OptionSpec& OptionSchema::number(const std::string& key, double fallback) {
  OptionSpec& o = add(key, OptionType::number);
  o.value = fallback;
  o.metavar = "X";
  return o;
}
OptionSpec& OptionSchema::integer(const std::string& key, double fallback) {
  OptionSpec& o = add(key, OptionType::integer);
  o.value = fallback;
  o.metavar = "N";
  return o;
}
OptionSpec& OptionSchema::boolean(const std::string& key, bool fallback) {
  OptionSpec& o = add(key, OptionType::boolean);
  o.value = fallback ? 1 : 0;
  // A true default is turned off on the command line: --no-<key>.
  if (fallback) {
    o.flag = "--no-" + o.flag.substr(2);
    o.negated = true;
  }
  return o;
}
OptionSpec& OptionSchema::choice(const std::string& key, const std::string& fallback, std::vector<std::string> choices) {
  OptionSpec& o = add(key, OptionType::choice);
  o.text = fallback;
  o.metavar = join(choices, "|");
  o.choices = std::move(choices);
  return o;
}
OptionSpec& OptionSchema::numbers(const std::string& key, std::vector<double> fallback) {
  OptionSpec& o = add(key, OptionType::numbers);
  o.values = std::move(fallback);
  o.metavar = "X,Y,...";
  return o;
}
OptionSpec& OptionSchema::text(const std::string& key, const std::string& fallback) {
  OptionSpec& o = add(key, OptionType::text);
  o.text = fallback;
  o.metavar = "TEXT";
  return o;
}
OptionSpec& OptionSchema::object(const std::string& key) {
  OptionSpec& o = add(key, OptionType::object);
  o.has_default = false;
  o.metavar = "FILE.json";
  return o;
}

const OptionSpec* OptionSchema::find(const std::string& key) const {
  for (const OptionSpec& o : options_)
    if (o.key == key) return &o;
  return nullptr;
}
const OptionSpec* OptionSchema::find_flag(const std::string& flag) const {
  for (const OptionSpec& o : options_)
    if (o.cli && o.flag == flag) return &o;
  return nullptr;
}

OptionValues OptionSchema::parse(const std::string& text, OptionFace face) const {
  if (text.empty()) return parse(nlohmann::json::object(), face);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw Error(name_ + " options are not valid JSON");
  return parse(j, face);
}

OptionValues OptionSchema::parse(const nlohmann::json& j, OptionFace face) const {
  if (!j.is_object()) throw Error(name_ + " options must be an object");
  OptionValues out;
  for (const OptionSpec& o : options_) {
    OptionValues::Value v;
    v.number = o.value;
    v.text = o.text;
    v.numbers = o.values;
    out.values[o.key] = v;
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    const OptionSpec* o = find(it.key());
    if (!o || (face == OptionFace::api && !o->api)) {
      std::vector<std::string> keys;
      for (const OptionSpec& s : options_)
        if (face == OptionFace::cli ? s.cli : s.api) keys.push_back(s.name(face));
      throw Error("unknown " + name_ + " option '" + it.key() + "' (" + join(keys, ", ") + ")");
    }
    const nlohmann::json& x = it.value();
    // null and undefined (dropped by JSON.stringify) mean "not given".
    if (x.is_null()) continue;
    OptionValues::Value& v = out.values[o->key];
    v.given = true;
    switch (o->type) {
      case OptionType::number:
      case OptionType::integer:
        v.number = finite_number(*o, x, face);
        check_number(*o, v.number, face, shown(x));
        break;
      case OptionType::boolean:
        if (!x.is_boolean()) throw Error(o->name(face) + " must be true or false, got " + shown(x));
        v.number = x.get<bool>() ? 1 : 0;
        break;
      case OptionType::choice: {
        if (!x.is_string()) throw Error(o->name(face) + " must be " + o->constraint() + ", got " + shown(x));
        v.text = x.get<std::string>();
        bool known = false;
        for (const std::string& c : o->choices) known = known || c == v.text;
        if (!known) throw Error(o->name(face) + " must be " + o->constraint() + ", got " + shown(x));
        break;
      }
      case OptionType::numbers: {
        if (!x.is_array()) throw Error(o->name(face) + " must be " + o->constraint() + ", got " + shown(x));
        v.numbers.clear();
        for (const nlohmann::json& e : x) {
          if (!e.is_number()) throw Error(o->name(face) + " must be " + o->constraint() + ", got " + shown(x) + " (" + shown(e) + " is not a number)");
          const double n = e.get<double>();
          if (!std::isfinite(n) || !in_range(*o, n))
            throw Error(o->name(face) + " must be " + o->constraint() + ", got " + shown(x) + " (" + shown(e) + " is out of range)");
          v.numbers.push_back(n);
        }
        if (v.numbers.size() < o->min_count || (o->max_count && v.numbers.size() > o->max_count))
          throw Error(o->name(face) + " must be " + o->constraint() + ", got " + std::to_string(v.numbers.size()));
        break;
      }
      case OptionType::text:
        if (!x.is_string()) throw Error(o->name(face) + " must be text, got " + shown(x));
        v.text = x.get<std::string>();
        break;
      case OptionType::object:
        if (!x.is_object()) throw Error(o->name(face) + " must be an object, got " + shown(x));
        v.text = x.dump();
        break;
    }
  }
  return out;
}

void OptionSchema::check(const std::string& key, double value, OptionFace face) const {
  const OptionSpec* o = find(key);
  if (!o) throw Error("internal: no option '" + key + "' in " + name_);
  check_number(*o, value, face, format_number(value));
}

std::string OptionSchema::json(OptionFace face) const {
  nlohmann::json options = nlohmann::json::array();
  for (const OptionSpec& o : options_) {
    if (face == OptionFace::cli ? !o.cli : !o.api) continue;
    nlohmann::json e;
    e["key"] = o.key;
    if (o.cli && !o.flag.empty()) e["flag"] = o.flag;
    e["type"] = type_name(o.type);
    if (o.has_default) {
      switch (o.type) {
        case OptionType::number: e["default"] = o.value; break;
        case OptionType::integer: e["default"] = (long long)(o.value); break;
        case OptionType::boolean: e["default"] = o.value != 0; break;
        case OptionType::choice:
        case OptionType::text: e["default"] = o.text; break;
        case OptionType::numbers: e["default"] = o.values; break;
        case OptionType::object: break;
      }
    }
    if (bounded_below(o)) e["min"] = o.min;
    if (bounded_above(o)) e["max"] = o.max;
    if (o.min_open) e["minOpen"] = true;
    if (o.max_open) e["maxOpen"] = true;
    if (o.type == OptionType::numbers) {
      e["minCount"] = o.min_count;
      if (o.max_count) e["maxCount"] = o.max_count;
    }
    if (!o.choices.empty()) e["choices"] = o.choices;
    if (!o.unit.empty()) e["unit"] = o.unit;
    e["help"] = o.help;
    e["constraint"] = o.constraint();
    options.push_back(e);
  }
  return nlohmann::json{{"name", name_}, {"options", options}}.dump();
}

std::string option_help(const OptionSpec& o) {
  {
    std::string left = "      " + o.flag;
    if (o.type != OptionType::boolean) left += (o.metavar.rfind('=', 0) == 0 ? "" : " ") + o.metavar;
    std::string right = o.help;
    std::string facts;
    if (o.has_default && o.type != OptionType::boolean) {
      std::string d;
      if (o.type == OptionType::numbers) {
        std::vector<std::string> parts;
        for (double v : o.values) parts.push_back(format_number(v));
        d = join(parts, ",");
      } else if (o.type == OptionType::choice || o.type == OptionType::text) {
        d = o.text;
      } else {
        d = format_number(o.value);
      }
      if (!d.empty()) facts = "default " + d;
    }
    if (o.type == OptionType::number || o.type == OptionType::integer || o.type == OptionType::numbers) {
      const std::string c = o.constraint();
      facts += (facts.empty() ? "" : "; ") + c;
    }
    if (!facts.empty()) right += (right.empty() ? "" : " ") + std::string("(") + facts + ")";
    if (left.size() < 42) left.resize(42, ' ');
    else left += "\n" + std::string(42, ' ');
    // The help column wrapped at 110 characters.
    std::string line;
    size_t start = 0;
    while (start < right.size()) {
      size_t end = right.find(' ', start);
      if (end == std::string::npos) end = right.size();
      const std::string word = right.substr(start, end - start);
      if (!line.empty() && 42 + line.size() + 1 + word.size() > 110) {
        left += line + "\n" + std::string(42, ' ');
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
      start = end + 1;
    }
    return left + line + "\n";
  }
}

std::string OptionSchema::help() const {
  std::string out;
  for (const OptionSpec& o : options_)
    if (o.cli && !o.flag.empty()) out += option_help(o);
  return out;
}

std::string schemas_json(const std::vector<const OptionSchema*>& schemas, OptionFace face) {
  nlohmann::json j = nlohmann::json::object();
  for (const OptionSchema* s : schemas) j[s->name()] = nlohmann::json::parse(s->json(face));
  return j.dump();
}

}  // namespace formwerk
