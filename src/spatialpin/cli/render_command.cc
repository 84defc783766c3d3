#include "spatialpin/cli/commands.h"
void spatialpin::cli::RegisterRenderCommand(CLI::App& app) { app.add_subcommand("render", "Render a frame folder's meshes"); }
