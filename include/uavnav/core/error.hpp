// Error types that the command maps to exit statuses.
#pragma once

#include <stdexcept>
#include <string>

namespace uavnav {

// Bad usage or configuration: a key, a value or a combination that is not allowed.
// The message names the parameter, its value and what is allowed. Exit status 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that cannot be read or is not what it claims to be (corrupt model, bad JSON).
// Exit status 2 as well: it is bad input, not a crash.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failure that is not the user's input: a write that the disk refused (full, I/O error),
// failed jobs of a sweep. Exit status 1 (docs/reliability.md).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace uavnav
