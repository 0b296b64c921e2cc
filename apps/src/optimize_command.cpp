// Placeholder so the tree configures; replaced by the io/apps engineer.
#include "commands.hpp"

namespace lcl::apps {
void addOptimizeCommand(CLI::App& app) { app.add_subcommand("optimize", "not yet available"); }
}  // namespace lcl::apps
