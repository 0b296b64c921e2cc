#pragma once
// Runs the built `lcl` binary with arguments, capturing exit status, stdout and stderr.

#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "../io/temp_dir.hpp"

namespace lcl::apps::testing {

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string shellQuote(const std::string& arg) {
  std::string quoted = "'";
  for (const char c : arg) quoted += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

/// Runs `lcl args...`; stdout and stderr go to files in `dir`.
inline CliRun runLcl(const io::testing::TempDir& dir, const std::vector<std::string>& args) {
  std::string command = shellQuote(LCL_CLI_PATH);
  for (const std::string& arg : args) command += " " + shellQuote(arg);
  const std::string out_path = dir.file("stdout.txt");
  const std::string err_path = dir.file("stderr.txt");
  command += " >" + shellQuote(out_path) + " 2>" + shellQuote(err_path);
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = io::testing::readText(out_path);
  run.err = io::testing::readText(err_path);
  return run;
}

}  // namespace lcl::apps::testing
