// The error every bad user input becomes: "file:line:col: key: what was expected, got what".
#pragma once

#include <stdexcept>
#include <string>

#include "common/params.h"

namespace mmrl::bench {

/// A configuration or command-line error, already formatted for the user.
class ConfigError : public std::runtime_error {
 public:
  /// A NUL in `message` (from the input it echoes) is shown as \x00, not where the message ends.
  explicit ConfigError(const std::string& message) : std::runtime_error(WithoutNul(message)) {}
};

/// `text` with control characters (but newline and tab) and bytes that are not UTF-8 shown as
/// \xNN: input echoed in a message never drives the user's terminal.
std::string Printable(const std::string& text);

}  // namespace mmrl::bench
