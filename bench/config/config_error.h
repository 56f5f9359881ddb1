// The error every bad user input becomes: "file:line:col: key: what was expected, got what".
#pragma once

#include <stdexcept>
#include <string>

namespace mmrl::bench {

/// A configuration or command-line error, already formatted for the user.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `text` with control characters (but newline and tab) shown as \xNN: input echoed in a message
/// never drives the user's terminal.
std::string Printable(const std::string& text);

}  // namespace mmrl::bench
