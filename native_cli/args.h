// The CLI's commands as a table: each command names its synopsis, its summary and the option
// schemas it takes (the modules' and its own), and the parser, the usage errors and --help are
// made from that table alone.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/io.h"
#include "formwerk/core/options.h"

namespace formwerk::cli {

class Invocation;

struct Command {
  std::string name;       // "lod"
  std::string synopsis;   // "IN -o OUT_DIR [options]"
  std::string summary;    // what it does, a few lines (wrapped by --help)
  std::vector<const OptionSchema*> schemas;  // the options it takes, in --help order
  size_t min_positional = 1, max_positional = 1;
  std::vector<std::string> repeatable;  // flags that may be given more than once
  int (*run)(const Invocation&) = nullptr;
};

// One command's arguments, parsed against its schemas.
class Invocation {
 public:
  const Command* command = nullptr;
  std::vector<std::string> positional;
  // Every (flag, value) in the order given; switches have an empty value.
  std::vector<std::pair<std::string, std::string>> sequence;

  // The values of one of the command's schemas, checked (ranges, types) with the flags' names.
  OptionValues values(const OptionSchema& schema) const;
  bool has(const std::string& flag) const;
  // The last value of a flag ("" when absent), and every value of a repeatable one.
  std::string value(const std::string& flag) const;
  std::vector<std::string> all(const std::string& flag) const;
  // A required option: its value, else a usage error.
  std::string required(const std::string& flag) const;
};

Invocation parse_invocation(const Command& command, int argc, char** argv);
// "formwerk lod IN -o OUT_DIR [options]" and its summary and options.
std::string command_help(const Command& command);
std::string usage_line(const Command& command);

// `text` broken into lines of at most `width` characters, every line after the first indented.
std::string wrap(const std::string& text, size_t indent, size_t width);

// ---- What every command shares -------------------------------------------------------------
// How models are read (the global --elements).
extern ReadOptions g_read_options;
// Reads a model as --elements says; the reader's warnings go to stderr.
Mesh read_model(const std::string& path, ReadReport* report = nullptr);
// A stage of the work on stderr, when stderr is a terminal.
void progress(const std::string& stage);
// Stage lines and progress on stderr: when it is a terminal, or always with FORMWERK_PROGRESS=1 (never
// with FORMWERK_PROGRESS=0).
bool progress_is_shown();
bool stderr_is_terminal();
bool ends_with(const std::string& s, const std::string& suffix);
void write_text_atomically(const std::string& path, const std::string& text);

// The commands of each group (cmd_*.cpp).
std::vector<Command> core_commands();
std::vector<Command> lod_commands();
std::vector<Command> gestalt_commands();
std::vector<Command> stylize_commands();
std::vector<Command> growth_commands();

}  // namespace formwerk::cli
