#include "spatialpin/cli/commands.h"
void spatialpin::cli::RegisterSynthCommand(CLI::App& app) { app.add_subcommand("synth", "Generate synthetic scenes"); }
