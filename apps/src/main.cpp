// The `lcl` command-line tool: loosely coupled fusion of SLAM and SCR poses, pose-graph
// optimization and evaluation. `lcl --help` lists the subcommands.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"
#include "lcl/io/interrupt_cleanup.hpp"

int main(int argc, char** argv) {
  lcl::io::removeTemporaryFilesOnSignal();  // Ctrl-C leaves no half-written output behind
  CLI::App app{"lcl: loosely coupled LiDAR localization (SLAM + scene coordinate regression)"};
  app.require_subcommand(1);
  lcl::apps::addOptimizeCommand(app);
  lcl::apps::addFuseCommand(app);
  lcl::apps::addEvalCommand(app);
  lcl::apps::addSynthCommand(app);
  // CLI11 says only "A subcommand is required" for `lcl fsue ...`: name the word it did not know.
  std::string known;
  bool is_known = false;
  for (const CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    known += (known.empty() ? "" : ", ") + command->get_name();
    is_known = is_known || (argc > 1 && command->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !is_known) {
    std::fprintf(stderr, "lcl: error: unknown command '%s' (the commands: %s; --help lists them)\n",
                 argv[1], known.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // A usage error: one line like every other error, exit code 2 as usage errors have.
    std::string message = e.what();
    std::replace(message.begin(), message.end(), '\n', ' ');
    std::fprintf(stderr, "lcl: error: %s (--help lists the options)\n", message.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lcl: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
