// `spatialpin export`: the QA pairs of a batch or synth output as a VLM training set.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "spatialpin/cli/commands.h"
#include "spatialpin/batch/training_export.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {

void RegisterExportCommand(CLI::App& app) {
  struct Args {
    std::string in, out, format = "openai", image_root;
    bool data_url = false, context = false, force = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write the QA pairs of a `spatialpin batch` or `spatialpin synth` output as a VLM training set");
  cmd->add_option("input", a->in, "A batch output (geometric answers) or a synth output (ground-truth answers)")
      ->required();
  cmd->add_option("--format", a->format, "openai: chat fine-tuning messages; llava: LLaVA conversations")
      ->capture_default_str();
  cmd->add_option("-o,--out", a->out, "Output file: .jsonl (one record per line) or .json (one array)")->required();
  cmd->add_flag("--data-url", a->data_url, "openai: embed each image as a base64 data URL instead of a path");
  cmd->add_flag("--context", a->context, "Put the scene's spatial-context text (batch outputs) before each question");
  cmd->add_option("--image-root", a->image_root, "Write image paths relative to this folder (default: the file's)");
  cmd->add_flag("--force", a->force, "Replace an existing output file");
  cmd->callback([a] {
    batch::ExportOptions options;
    options.format = batch::ParseTrainingFormat(a->format);
    options.data_url = a->data_url;
    options.with_context = a->context;
    options.image_root = a->image_root;
    if (std::filesystem::exists(a->out) && !a->force)
      throw Error(fmt::format("{}: exists; choose another -o or pass --force", a->out));
    const int n = batch::WriteTrainingSet(a->in, a->out, options);
    std::printf("export: wrote %d %s records to %s\n", n, a->format.c_str(), a->out.c_str());
  });
}

}  // namespace spatialpin::cli
