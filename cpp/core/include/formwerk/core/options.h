// Option schemas: each module declares its options once (name as the JS API and JSON spell it,
// CLI flag, type, default, range, unit, help), and every face reads them through it. The CLI
// maps its flags to the same names, the wasm bindings take the JS API's option objects, and the
// web app builds its forms from the exported schema, so defaults, ranges and messages agree.
#pragma once

#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace formwerk {

// Whose spelling a message uses: the JS API's key ("woodError") or the CLI's flag ("--wood-error").
enum class OptionFace { api, cli };

enum class OptionType {
  number,   // a finite number
  integer,  // a whole number
  boolean,  // true or false; on the CLI a switch (a negated one turns a true default off)
  choice,   // one of a list of names
  numbers,  // a list of numbers; on the CLI separated by commas
  text,     // any string (a path, a list of ids)
  object,   // a JSON object; on the CLI the path of a JSON file
};

// One option. Built with the chained setters of OptionSchema::add.
struct OptionSpec {
  std::string key;                 // JS API / JSON name, camelCase
  std::string flag;                // CLI flag ("--wood-error"); empty: not on the command line
  OptionType type = OptionType::number;
  double value = 0;                // default of number, integer, boolean (0/1)
  std::string text;                // default of choice and text
  std::vector<double> values;      // default of numbers
  bool has_default = true;         // false: absent means "not given" (the command decides)
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;  // (min, ...) instead of [min, ...
  size_t min_count = 0, max_count = 0;      // numbers: how many (max_count 0 = any)
  std::vector<std::string> choices;         // choice: the names, the default among them
  std::string unit;                // "unit-cube units", "mesh units", "degrees", "triangles"
  std::string metavar;             // the CLI's value placeholder ("E", "N", "X,Y,Z")
  std::string help;                // one sentence, for --help and the schema
  bool negated = false;            // boolean: the flag sets false (--no-occlusion)
  bool api = true, cli = true;     // which faces offer it

  OptionSpec& cli_flag(std::string f) { flag = std::move(f); return *this; }
  OptionSpec& range(double lo, double hi) { min = lo; max = hi; return *this; }
  OptionSpec& at_least(double lo) { min = lo; return *this; }
  OptionSpec& open_min() { min_open = true; return *this; }
  OptionSpec& open_max() { max_open = true; return *this; }
  OptionSpec& count(size_t lo, size_t hi) { min_count = lo; max_count = hi; return *this; }
  OptionSpec& in(std::string u) { unit = std::move(u); return *this; }
  OptionSpec& meta(std::string m) { metavar = std::move(m); return *this; }
  OptionSpec& describe(std::string h) { help = std::move(h); return *this; }
  OptionSpec& no_default() { has_default = false; return *this; }
  OptionSpec& cli_only() { api = false; return *this; }
  OptionSpec& api_only() { cli = false; flag.clear(); return *this; }

  // "in (0, 1)", "a whole number in [1, 20]", "one of alpha, poly": what a message says it must be.
  std::string constraint() const;
  // How a face spells it.
  const std::string& name(OptionFace face) const { return face == OptionFace::cli && !flag.empty() ? flag : key; }
};

// The values an options object held, checked; absent options read as their defaults.
class OptionValues {
 public:
  bool given(const std::string& key) const;     // set by the caller (not the default)
  double number(const std::string& key) const;  // number, integer, boolean (0/1)
  long long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& text(const std::string& key) const;          // choice, text, object (its JSON)
  const std::vector<double>& numbers(const std::string& key) const;

  struct Value {
    double number = 0;
    std::string text;
    std::vector<double> numbers;
    bool given = false;
  };
  std::map<std::string, Value> values;  // by key, every option of the schema
 private:
  const Value& at(const std::string& key) const;
};

class OptionSchema {
 public:
  explicit OptionSchema(std::string name) : name_(std::move(name)) {}
  const std::string& name() const { return name_; }

  // Add an option; the flag defaults to the key in kebab case ("woodError" -> "--wood-error").
  OptionSpec& number(const std::string& key, double fallback);
  OptionSpec& integer(const std::string& key, double fallback);
  OptionSpec& boolean(const std::string& key, bool fallback);
  OptionSpec& choice(const std::string& key, const std::string& fallback, std::vector<std::string> choices);
  OptionSpec& numbers(const std::string& key, std::vector<double> fallback);
  OptionSpec& text(const std::string& key, const std::string& fallback);
  OptionSpec& object(const std::string& key);

  const std::vector<OptionSpec>& options() const { return options_; }
  const OptionSpec* find(const std::string& key) const;
  const OptionSpec* find_flag(const std::string& flag) const;

  // Checks an options object (JSON text or a parsed object): unknown keys, wrong types, NaN and
  // infinities (the JS wrapper sends them as the strings "NaN", "Infinity"), values out of range.
  // Throws formwerk::Error naming the option as `face` spells it. Empty text is {}.
  OptionValues parse(const std::string& json, OptionFace face = OptionFace::api) const;
  OptionValues parse(const nlohmann::json& object, OptionFace face = OptionFace::api) const;
  // One value against its option's type and range (for C++ callers that fill structs directly).
  void check(const std::string& key, double value, OptionFace face = OptionFace::api) const;

  // The schema as JSON: {"name", "options": [{"key", "flag", "type", "default", "min", "max",
  // "minOpen", "maxOpen", "minCount", "maxCount", "choices", "unit", "help"}]} (API options only
  // when `face` is api, CLI ones when cli).
  std::string json(OptionFace face = OptionFace::api) const;
  // The CLI's help lines: "      --flag META   help (default ...; range)" per CLI option.
  std::string help() const;

 private:
  OptionSpec& add(const std::string& key, OptionType type);
  std::string name_;
  std::vector<OptionSpec> options_;
};

// One option's --help line(s): "      --flag META   help (default ...; range)".
std::string option_help(const OptionSpec& option);
// "woodError" -> "--wood-error".
std::string flag_from_key(const std::string& key);
// Several schemas as one JSON object keyed by their names (what the faces export).
std::string schemas_json(const std::vector<const OptionSchema*>& schemas, OptionFace face = OptionFace::api);

}  // namespace formwerk
