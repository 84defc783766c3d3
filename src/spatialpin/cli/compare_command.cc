#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/cli/commands.h"
#include "spatialpin/util/output_dir.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/cli/utf8_option.h"
#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/reason/change_answers.h"
#include "spatialpin/reason/object_association.h"
#include "spatialpin/reason/scene_compare.h"
#include "spatialpin/reason/vlm_questions.h"
#include "spatialpin/scene/scene_folder.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/units.h"

namespace spatialpin::cli {
namespace {


void PrintSummary(const SceneChange& c) {
  const CameraChange& cam = c.camera;
  std::printf("camera: moved %.1f cm (x %+.1f, y %+.1f, z %+.1f cm), turned %.1f deg %s, shot angle %.1f -> %.1f deg "
              "(aligned by %s, %d static objects)\n",
              cam.translation_m.norm() * 100, cam.translation_m.x() * 100, cam.translation_m.y() * 100,
              cam.translation_m.z() * 100, std::abs(cam.yaw_rad) * kRadToDeg,
              cam.yaw_rad > 0 ? "counter-clockwise" : "clockwise", cam.pitch_a_rad * kRadToDeg,
              cam.pitch_b_rad * kRadToDeg, cam.source.c_str(), cam.static_objects);
  for (const auto& o : c.objects) {
    std::printf("  %d -> %d %s: %s %.1f cm (x %+.1f, y %+.1f, z %+.1f cm), yaw %+.1f deg, tilt %.1f -> %.1f deg%s\n",
                o.id_a, o.id_b, o.name.c_str(), o.moved ? "moved" : "stayed", o.Distance() * 100,
                o.translation_m.x() * 100, o.translation_m.y() * 100, o.translation_m.z() * 100,
                o.yaw_rad * kRadToDeg, o.tilt_a_rad * kRadToDeg, o.tilt_b_rad * kRadToDeg,
                o.static_inlier ? " [static]" : "");
  }
  for (int id : c.association.disappeared) std::printf("  disappeared: %d %s\n", id, c.names_a.at(id).c_str());
  for (int id : c.association.appeared) std::printf("  appeared: %d %s\n", id, c.names_b.at(id).c_str());
}

}  // namespace

void RegisterCompareCommand(CLI::App& app) {
  struct Args {
    std::string a, b, out;
    std::vector<std::string> questions;
    bool json = false, force = false, no_color = false;
    SceneFlags flags;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Compare two images of a scene: associate objects, measure how each moved, turned and tilted and how "
                 "the camera moved, and answer questions about the change (IrSD)");
  cmd->add_option("a", args->a, "Before: a frame folder (reconstructed first) or a `spatialpin scene` output")->required();
  cmd->add_option("b", args->b, "After: a frame folder or a `spatialpin scene` output")->required();
  cmd->add_option("-q,--question", args->questions, "A question about the change (repeatable)")
      ->check(Utf8Text());
  cmd->add_option("-o,--out", args->out, "Output folder: change.json, answers.jsonl, a/ and b/ for reconstructed frames");
  // For frame folders, as `spatialpin scene`; with --vlm the questions also go to the VLM with
  // both images, both contexts and the camera change.
  AddSceneFlags(cmd, &args->flags);
  cmd->add_flag("--no-color", args->no_color, "Associate objects without their mean colours");
  cmd->add_flag("--force", args->force, "Write into a non-empty output folder");
  cmd->add_flag("--json", args->json, "Print the change and the answers as JSON");
  cmd->callback([args, cmd] {
    const ScenePipeline pipeline(ToPipelineOptions(args->flags, *cmd));
    const std::filesystem::path out = args->out;
    if (!out.empty()) {
      PrepareOutputDir(out, "change.json", args->force, args->a);
      if (std::filesystem::exists(args->b) && std::filesystem::equivalent(out, args->b))
        throw Error(fmt::format("{}: the output folder is input B; choose another", out.string()));
    }
    // Frame folders are reconstructed (and written to a/, b/); scene folders are read.
    const bool reconstruct_a = !std::filesystem::exists(std::filesystem::path(args->a) / "scene.json");
    const bool reconstruct_b = !std::filesystem::exists(std::filesystem::path(args->b) / "scene.json");
    SceneResult a = pipeline.LoadOrReconstruct(args->a);
    SceneResult b = pipeline.LoadOrReconstruct(args->b);
    std::map<int, Eigen::Vector3d> colors_a, colors_b;
    if (!args->no_color && a.frame && b.frame) {
      colors_a = MeanMaskColors(*a.frame);
      colors_b = MeanMaskColors(*b.frame);
    }
    const SceneChange change = CompareScenes(a.scene, b.scene, colors_a, colors_b);
    std::vector<ChangeAnswer> answers;
    for (const auto& q : args->questions) answers.push_back(AnswerChangeQuestion(change, q));
    std::vector<VlmAnswer> vlm_answers;
    if (pipeline.vlm() && !args->questions.empty()) {
      for (const auto* r : {&a, &b})
        if (!r->frame)
          throw Error(fmt::format("{}: its frame folder '{}' does not load, so there is no image for the VLM",
                                  (r == &a ? args->a : args->b), r->scene.frame_dir));
      for (const auto& q : args->questions)
        vlm_answers.push_back(AskAboutChange(*pipeline.vlm(), a.frame->rgb, a.scene, b.frame->rgb, b.scene, change, q,
                                             pipeline.VlmConversationOptions()));
    }

    nlohmann::json answers_json = nlohmann::json::array();
    for (size_t i = 0; i < answers.size(); ++i) {
      nlohmann::json j = ChangeAnswerToJson(answers[i]);
      j["question"] = args->questions[i];
      if (!vlm_answers.empty())
        j["vlm"] = {{"answer", vlm_answers[i].answer}, {"reasoning", vlm_answers[i].reasoning}};
      answers_json.push_back(j);
    }
    const nlohmann::json change_json = SceneChangeToJson(change);
    if (!out.empty()) {
      if (reconstruct_a) WriteSceneResult(a, out / "a");
      if (reconstruct_b) WriteSceneResult(b, out / "b");
      WriteJsonFileAtomic(out / "change.json", change_json);
      std::string lines;
      for (const auto& j : answers_json) lines += j.dump() + "\n";
      if (!answers.empty()) WriteFileAtomic(out / "answers.jsonl", lines);
    }
    if (args->json) {
      std::printf("%s\n", nlohmann::json{{"change", change_json}, {"answers", answers_json}}.dump(2).c_str());
      return;
    }
    for (const auto* r : {&a, &b})
      if (!r->frame && !args->no_color)
        std::printf("note: %s: its frame folder '%s' does not load, so no colours\n",
                    (r == &a ? args->a : args->b).c_str(), r->scene.frame_dir.c_str());
    PrintSummary(change);
    for (size_t i = 0; i < answers.size(); ++i) {
      std::printf("Q: %s\nA: %s\n   %s\n", args->questions[i].c_str(), answers[i].text.c_str(),
                  answers[i].evidence.c_str());
      if (!vlm_answers.empty()) std::printf("VLM: %s\n", vlm_answers[i].answer.c_str());
    }
    if (!out.empty()) std::printf("wrote %s/change.json%s\n", out.c_str(), answers.empty() ? "" : " and answers.jsonl");
  });
}

}  // namespace spatialpin::cli
