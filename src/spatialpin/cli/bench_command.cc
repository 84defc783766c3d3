#include "spatialpin/cli/commands.h"
void spatialpin::cli::RegisterBenchCommand(CLI::App& app) { app.add_subcommand("bench", "Time the core stages"); }
