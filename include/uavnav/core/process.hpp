// Child processes without a shell: the arguments are passed as they are, so no path or name
// can be read as shell syntax (quotes, ';', '$', spaces are all plain characters).
#pragma once

#include <string>
#include <vector>

namespace uavnav {

// Runs argv[0] (looked up on PATH when it has no '/') with the arguments argv[1..] and waits.
// Returns the exit status, 128 + the signal number when it was killed, or -1 when it could
// not be started. With quiet, its stdout and stderr go to /dev/null.
int run_process(const std::vector<std::string>& argv, bool quiet = false);

}  // namespace uavnav
