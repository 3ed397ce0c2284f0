// formwerk: the command-line front end of the Formwerk core, for batch work and regression tests.
// Exit codes: 0 success, 2 bad input or bad usage (one line on stderr), 1 unexpected internal error.
// The commands live in cmd_*.cpp as a table (args.h); this file dispatches and prints the help.
#include <cstring>
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "formwerk/core/core_options.h"
#include "formwerk/core/error.h"
#include "formwerk/core/parallel.h"

using namespace formwerk;
using namespace formwerk::cli;

namespace {

std::vector<Command> all_commands() {
  std::vector<Command> all;
  for (auto group : {core_commands, lod_commands, gestalt_commands, stylize_commands, growth_commands})
    for (Command& c : group()) all.push_back(std::move(c));
  return all;
}

const char* kFooter = R"(Every command that reads a model:
)";

const char* kNotes = R"(Readers: .obj .ply .stl .off .gltf .glb (Draco, meshopt, quantized)   Writers: .glb .gltf .obj .stl
Exit codes: 0 success, 2 bad input or usage (message on stderr), 1 internal error.
Environment: FORMWERK_THREADS=N runs the parallel parts on N threads (default: all hardware threads).
)";

std::string global_help(const std::vector<Command>& commands) {
  std::string out = "formwerk - abstraction, simplification and growth of 3D shapes\n\nUsage:\n";
  for (const Command& c : commands) {
    std::string left = "  formwerk " + c.name + " " + c.synopsis;
    // The summary's first sentence ("Sec. 3.4" and "Eq. 5.14" do not end one).
    size_t end = c.summary.find(". ");
    while (end != std::string::npos && end >= 3 && (c.summary.compare(end - 3, 3, "Sec") == 0 || c.summary.compare(end - 2, 2, "Eq") == 0))
      end = c.summary.find(". ", end + 1);
    const std::string first = end == std::string::npos ? c.summary : c.summary.substr(0, end + 1);
    out += left + "\n      " + wrap(first, 6, 110) + "\n";
  }
  out += "  formwerk COMMAND --help                 the command's options\n  formwerk --help | --help-all | --version\n\n";
  out += kFooter + option_help(*read_schema().find("elements")) + kNotes;
  return out;
}

// Every command's help, for the README's CLI reference (scripts/cli-reference).
std::string full_reference(const std::vector<Command>& commands) {
  std::string out;
  for (const Command& c : commands) out += command_help(c) + "\n";
  out += kFooter + option_help(*read_schema().find("elements")) + kNotes;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<Command> commands = all_commands();
  if (argc < 2) {
    std::cerr << global_help(commands);
    return 2;
  }
  const std::string cmd = argv[1];
  try {
    // --elements applies to every command: take it out before the command sees its arguments.
    for (int i = 2; i < argc; ++i) {
      if (std::strcmp(argv[i], "--elements") != 0) continue;
      if (i + 1 >= argc) throw Error("option --elements needs a value (node, primitive or component)");
      g_read_options.elements = element_mode_from_name(read_schema().parse(nlohmann::json{{"elements", argv[i + 1]}}, OptionFace::cli).text("elements"));
      for (int k = i; k + 2 < argc; ++k) argv[k] = argv[k + 2];
      argc -= 2;
      --i;
    }
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << global_help(commands);
      return 0;
    }
    if (cmd == "--help-all") {
      std::cout << full_reference(commands);
      return 0;
    }
    if (cmd == "--version") {
      std::cout << "formwerk 0.1.0\n";
      return 0;
    }
    for (const Command& c : commands) {
      if (c.name != cmd) continue;
      for (int i = 2; i < argc; ++i)
        if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
          std::cout << command_help(c);
          return 0;
        }
      default_threads();  // a bad FORMWERK_THREADS is reported before any work
      return c.run(parse_invocation(c, argc, argv));
    }
    throw Error("unknown command '" + cmd + "' (see formwerk --help)");
  } catch (const Error& e) {
    std::cerr << "formwerk: " << e.what() << std::endl;
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "formwerk: out of memory (input too large?)" << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "formwerk: internal error: " << e.what() << std::endl;
    return 1;
  }
}
