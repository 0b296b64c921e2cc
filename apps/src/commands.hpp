#pragma once
// Each subcommand of the `lcl` tool lives in its own <name>_command.cpp and registers itself
// on the top-level CLI11 app here. A command reports failure by throwing: main() turns every
// exception into one line on stderr and a non-zero exit.

#include <CLI/CLI.hpp>

namespace lcl::apps {

void addOptimizeCommand(CLI::App& app);
void addFuseCommand(CLI::App& app);
void addEvalCommand(CLI::App& app);
void addSynthCommand(CLI::App& app);

}  // namespace lcl::apps
