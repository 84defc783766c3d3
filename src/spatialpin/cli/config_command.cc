// `spatialpin config --print`: the effective models configuration — the
// config file, then the flags — with every secret masked.

#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/cli/commands.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/run/mask_secrets.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {
namespace {

nlohmann::json Optional(const std::optional<std::string>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

// The VLM connection as MakeVlm would resolve it: flags, else the environment.
// The key itself is never read into the output: only whether it is set.
nlohmann::json VlmSection(const SceneFlags& f) {
  const VlmOptions& o = f.vlm_options;
  const auto setting = [](const std::string& flag, const char* var) {
    return flag.empty() ? Optional(ProcessEnv(var)) : nlohmann::json(flag);
  };
  return {{"enabled", f.vlm},
          {"base_url", setting(o.base_url, "SPATIALPIN_VLM_BASE_URL")},
          {"model", setting(o.model, "SPATIALPIN_VLM_MODEL")},
          {"temperature", o.temperature ? nlohmann::json(*o.temperature) : nlohmann::json()},
          {"max_tokens", o.max_tokens ? nlohmann::json(*o.max_tokens) : nlohmann::json()},
          {"max_image_side", o.max_image_side},
          {"reprompts", o.reprompts},
          {"timeout_s", o.http.timeout_s},
          {"record_dir", o.record_dir},
          {"replay_dir", o.replay_dir}};
}

}  // namespace

void RegisterConfigCommand(CLI::App& app) {
  struct Args {
    bool print = false;
    SceneFlags scene;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "config", "Show the effective configuration: models config file + flags, VLM settings, API key set/unset");
  cmd->add_flag("--print", a->print, "Print the effective configuration as JSON (secrets masked)")->required();
  AddSceneFlags(cmd, &a->scene);
  cmd->callback([a, cmd] {
    // The VLM is described, not built: printing needs no server and no key.
    SceneFlags flags = a->scene;
    flags.vlm = false;
    const ScenePipeline pipeline(ToPipelineOptions(flags, *cmd));
    nlohmann::json doc{{"models", pipeline.Describe()}, {"vlm", VlmSection(a->scene)}};
    if (!a->scene.config.empty())
      doc["config_file"] = {{"path", a->scene.config}, {"contents", ReadJsonFile(a->scene.config)}};
    nlohmann::json env = nlohmann::json::object();
    for (const char* var : {"SPATIALPIN_VLM_API_KEY", "OPENAI_API_KEY"}) env[var] = ProcessEnv(var) ? "set" : "unset";
    for (const char* var : {"SPATIALPIN_VLM_BASE_URL", "SPATIALPIN_VLM_MODEL"}) env[var] = Optional(ProcessEnv(var));
    // After masking: the key variables are masked by name, but set/unset is what to show.
    nlohmann::json masked = MaskSecrets(doc);
    masked["environment"] = MaskSecrets(env);
    for (const char* var : {"SPATIALPIN_VLM_API_KEY", "OPENAI_API_KEY"}) masked["environment"][var] = env[var];
    std::printf("%s\n", masked.dump(2).c_str());
  });
}

}  // namespace spatialpin::cli
