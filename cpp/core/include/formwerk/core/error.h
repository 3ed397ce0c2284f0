// The one exception type of Formwerk. Its message tells the user what was wrong with their input;
// the CLI maps it to exit code 2 and the wasm bindings to a JavaScript Error.
#pragma once
#include <stdexcept>
#include <string>

namespace formwerk {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Thrown by long-running work when its progress callback asks to stop.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace formwerk
