#include <cstdio>
#include <memory>
#include <string>

#include "spatialpin/cli/commands.h"
#include "spatialpin/cli/output_dir.h"
#include "spatialpin/eval/real/sunrgbd_import.h"
#include "spatialpin/eval/real/ycbv_import.h"

namespace spatialpin::cli {

void RegisterImportCommand(CLI::App& app) {
  struct Args {
    std::string dataset, src, out;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "import", "Convert a real RGB-D dataset sample into frame folders, each with a gt.json for `eval scene`");
  cmd->add_option("dataset", a->dataset, "ycbv | sunrgbd")->required()->check(CLI::IsMember({"ycbv", "sunrgbd"}));
  cmd->add_option("src", a->src, "Dataset folder (e.g. ../shared/data/real/ycbv-scene50-im629)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--out", a->out, "Output folder: one frame folder per imported frame")->required();
  cmd->add_flag("--force", a->force, "Write into a non-empty output folder");
  cmd->callback([a] {
    const auto frames = a->dataset == "ycbv" ? real::ImportYcbv(a->src) : real::ImportSunrgbd(a->src);
    // An earlier import of the same data is recognised by its first gt.json.
    PrepareOutputDir(a->out, frames.front().name + "/gt.json", a->force, a->src);
    real::WriteImportedFrames(frames, a->out);
    for (const auto& f : frames)
      std::printf("%s/%s: %zu objects with ground truth\n", a->out.c_str(), f.name.c_str(), f.boxes.size());
  });
}

}  // namespace spatialpin::cli
