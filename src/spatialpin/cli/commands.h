#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace spatialpin::cli {

// Each subcommand lives in its own <name>_command.cc and registers itself on
// the top-level app. The callback it sets runs after parsing succeeded; it
// throws spatialpin::Error on failure (exit 1) and returns normally on success.
void RegisterSynthCommand(CLI::App& app);
void RegisterRenderCommand(CLI::App& app);
void RegisterBenchCommand(CLI::App& app);
void RegisterEvalCommand(CLI::App& app);
void RegisterEvalVqaCommand(CLI::App& eval);  // under `eval`
void RegisterSceneCommand(CLI::App& app);
void RegisterImportCommand(CLI::App& app);
void RegisterAskCommand(CLI::App& app);
void RegisterPlanCommand(CLI::App& app);
void RegisterStackCommand(CLI::App& app);
void RegisterTasksCommand(CLI::App& app);
void RegisterCompareCommand(CLI::App& app);
void RegisterRunCommand(CLI::App& app);
void RegisterConfigCommand(CLI::App& app);
void RegisterBatchCommand(CLI::App& app);
void RegisterExportCommand(CLI::App& app);
void RegisterServeCommand(CLI::App& app);

}  // namespace spatialpin::cli
