#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "spatialpin/cli/commands.h"
#include "spatialpin/util/error.h"

int main(int argc, char** argv) {
  CLI::App app{"spatialpin: metric 3D scenes from one image, for spatial VQA and robot planning"};
  app.set_version_flag("--version", std::string("spatialpin ") + SPATIALPIN_VERSION);
  app.require_subcommand(1);
  spatialpin::cli::RegisterSynthCommand(app);
  spatialpin::cli::RegisterRenderCommand(app);
  spatialpin::cli::RegisterSceneCommand(app);
  spatialpin::cli::RegisterBenchCommand(app);
  spatialpin::cli::RegisterEvalCommand(app);
  spatialpin::cli::RegisterImportCommand(app);
  spatialpin::cli::RegisterPlanCommand(app);
  spatialpin::cli::RegisterStackCommand(app);
  spatialpin::cli::RegisterTasksCommand(app);
  spatialpin::cli::RegisterAskCommand(app);
  spatialpin::cli::RegisterCompareCommand(app);
  spatialpin::cli::RegisterRunCommand(app);
  spatialpin::cli::RegisterConfigCommand(app);
  spatialpin::cli::RegisterBatchCommand(app);
  spatialpin::cli::RegisterExportCommand(app);
  spatialpin::cli::RegisterServeCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const spatialpin::Error& e) {
    std::fprintf(stderr, "spatialpin: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "spatialpin: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
