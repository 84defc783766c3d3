#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "spatialpin/cli/commands.h"
#include "spatialpin/eval/real/perception_eval.h"
#include "spatialpin/eval/scene_eval/scene_eval.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {

namespace {

void RegisterEvalSceneCommand(CLI::App& eval) {
  struct Args {
    std::vector<std::string> gt, pred;
    std::string gt_dir, pred_dir;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = eval.add_subcommand(
      "scene", "Score reconstructed scenes (scene.json) against ground truth (gt.json): centre, size, axis and tilt "
               "errors per object in the camera frame, with pooled medians and 90th percentiles");
  cmd->add_option("--gt", args->gt, "Ground-truth file; repeat, paired in order with --pred");
  cmd->add_option("--pred", args->pred, "Predicted scene.json; repeat, paired in order with --gt");
  cmd->add_option("--gt-dir", args->gt_dir, "Folder of scene folders holding gt.json (e.g. a synth output)");
  cmd->add_option("--pred-dir", args->pred_dir,
                  "Folder of scene folders holding scene.json, matched to --gt-dir by folder name");
  cmd->add_flag("--json", args->json, "Print the report as JSON (schema spatialpin-scene-eval/1)");
  cmd->callback([args] {
    if (args->gt.size() != args->pred.size())
      throw Error(fmt::format("eval scene: {} --gt file(s) but {} --pred file(s); give them in pairs", args->gt.size(),
                              args->pred.size()));
    if (args->gt_dir.empty() != args->pred_dir.empty())
      throw Error("eval scene: --gt-dir and --pred-dir go together");
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> pairs;
    for (std::size_t i = 0; i < args->gt.size(); ++i) pairs.emplace_back(args->gt[i], args->pred[i]);
    if (!args->gt_dir.empty())
      for (auto& p : PairSceneDirs(args->gt_dir, args->pred_dir)) pairs.push_back(std::move(p));
    if (pairs.empty()) throw Error("eval scene: nothing to evaluate; give --gt/--pred or --gt-dir/--pred-dir");
    const SceneEvalReport report = EvaluateScenePairs(pairs);
    if (args->json) {
      std::printf("%s\n", ReportToJson(report).dump(2).c_str());
    } else {
      std::printf("%s", ReportToText(report).c_str());
    }
  });
}

void RegisterEvalPerceptionCommand(CLI::App& eval) {
  struct Args {
    std::string table, src, masks_out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = eval.add_subcommand(
      "perception",
      "The real RGB-D perception tables (Markdown) from a shared real-frame source folder: masks (YCB-V mask IoU "
      "from tight, loose and 3D-box-projection boxes per segmenter), lift (YCB-V depth-lift centre and size error), "
      "proposals (YCB-V objects found without boxes), sun (SUN RGB-D sizes and distances in the paper's ranges)");
  cmd->add_option("table", args->table, "masks | lift | proposals | sun")
      ->required()
      ->check(CLI::IsMember({"masks", "lift", "proposals", "sun"}));
  cmd->add_option("src", args->src, "Source folder, e.g. ../shared/data/real/ycbv-scene50-im629")->required();
  cmd->add_option("--masks-out", args->masks_out,
                  "sun: write each frame's masks as numbered marks on its image (FRAME_boxes.png, "
                  "FRAME_proposals.png) into this folder");
  cmd->callback([args] {
    std::string text;
    if (args->table == "masks") text = real::YcbvMaskTable(args->src);
    if (args->table == "lift") text = real::YcbvLiftTable(args->src);
    if (args->table == "proposals") text = real::YcbvProposalTable(args->src);
    if (args->table == "sun") text = real::SunrgbdTable(args->src, args->masks_out);
    std::printf("%s", text.c_str());
  });
}

}  // namespace

void RegisterEvalCommand(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "Evaluate predictions against ground truth");
  eval->require_subcommand(1);
  RegisterEvalSceneCommand(*eval);
  RegisterEvalVqaCommand(*eval);
  RegisterEvalPerceptionCommand(*eval);
}

}  // namespace spatialpin::cli
