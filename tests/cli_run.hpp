// Running the built `uavnav` from a test, the way a user would (shared by the CLI tests).
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace uavnav::cli_test {

struct CliRun {
  int status = -1;     // exit status; 128 + n for signal n (137: the 60 s timeout killed it)
  std::string output;  // stdout and stderr together (or stdout alone)
};

// Runs a shell command line and collects what it prints on stdout.
inline CliRun run_command(const std::string& command) {
  CliRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) r.output += buffer;
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// Runs `uavnav ARGS` through the shell with a 60 s timeout, so that a hang fails the test
// instead of blocking the suite. With stdout_only, stderr is discarded.
inline CliRun run_uavnav(const std::string& args, bool stdout_only = false) {
  return run_command("timeout -s KILL 60 " + std::string(UAVNAV_CLI_PATH) + " " + args +
                     (stdout_only ? " 2>/dev/null" : " 2>&1"));
}

// `text` single-quoted for the shell of run_uavnav (' written as '\'').
inline std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace uavnav::cli_test
