// The `lcl` command-line tool: loosely coupled fusion of SLAM and SCR poses, pose-graph
// optimization and evaluation. `lcl --help` lists the subcommands.
#include <cstdio>
#include <exception>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"lcl: loosely coupled LiDAR localization (SLAM + scene coordinate regression)"};
  app.require_subcommand(1);
  lcl::apps::addOptimizeCommand(app);
  lcl::apps::addFuseCommand(app);
  lcl::apps::addEvalCommand(app);
  lcl::apps::addSynthCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lcl: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
