#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/cli/commands.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/cli/utf8_option.h"
#include "spatialpin/reason/answer_parse.h"
#include "spatialpin/reason/geometric_answerer.h"

namespace spatialpin::cli {
namespace {

// A VLM reply with the number read out of it, when it states one.
nlohmann::json VlmAnswerToJson(const std::string& question, const VlmAnswer& a) {
  nlohmann::json j = {{"question", question}, {"answer", a.answer}, {"answerer", "vlm"}, {"evidence", a.reasoning}};
  if (auto length = ParseQuantity(a.answer, Dimension::kLength, "cm")) {
    j["value_si"] = length->value_si;
    j["unit_si"] = "m";
  } else if (auto angle = ParseQuantity(a.answer, Dimension::kAngle)) {
    j["value_si"] = angle->value_si;
    j["unit_si"] = "rad";
    j["value"] = angle->value_si * 180 / std::numbers::pi;
    j["unit"] = "deg";
  }
  if (j.contains("unit_si") && j["unit_si"] == "m") {
    j["value"] = j["value_si"].get<double>() * 100;
    j["unit"] = "cm";
  }
  return j;
}

}  // namespace

void RegisterAskCommand(CLI::App& app) {
  struct Args {
    std::string input, answerer = "geometric";
    std::vector<std::string> questions;
    bool json = false;
    SceneFlags flags;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "ask", "Answer spatial questions about a scene folder (from `spatialpin scene`) or a frame folder");
  cmd->add_option("scene", a->input, "Scene folder (scene.json, meshes/) or frame folder (reconstructed first)")
      ->required();
  cmd->add_option("-q,--question", a->questions, "A question; repeat for several")
      ->required()
      ->check(Utf8Text())
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--answerer", a->answerer,
                  "geometric: template questions answered from the 3D scene, no VLM | vlm: the VLM after the "
                  "progressive prompting (implies --vlm; see --vlm-*)")
      ->check(CLI::IsMember({"geometric", "vlm"}));
  AddSceneFlags(cmd, &a->flags);
  cmd->add_flag("--json", a->json, "Print one JSON record per question");
  cmd->callback([a, cmd] {
    const bool use_vlm = a->answerer == "vlm";
    a->flags.vlm = a->flags.vlm || use_vlm;
    const ScenePipeline pipeline(ToPipelineOptions(a->flags, *cmd));
    const SceneResult result = pipeline.LoadOrReconstruct(a->input);
    nlohmann::json records = nlohmann::json::array();
    for (const std::string& q : a->questions) {
      if (use_vlm) {
        const VlmAnswer answer = result.conversation->Ask(q);
        if (a->json) {
          records.push_back(VlmAnswerToJson(q, answer));
        } else {
          std::printf("Q: %s\nA: %s\n", q.c_str(), answer.answer.c_str());
          if (!answer.reasoning.empty()) std::printf("   [vlm] %s\n", answer.reasoning.c_str());
        }
        continue;
      }
      const Answer answer = AnswerGeometric(result.scene, q);
      if (a->json) {
        records.push_back(AnswerToJson(q, answer));
        continue;
      }
      std::printf("Q: %s\nA: %s\n", q.c_str(), answer.text.c_str());
      if (answer.type != Answer::Type::kNotTemplate)
        std::printf("   [%s] %s\n", answer.template_family.c_str(), answer.evidence.c_str());
    }
    if (a->json) std::printf("%s\n", records.dump(2).c_str());
  });
}

}  // namespace spatialpin::cli
