// Keyword arguments -> PipelineOptions, named like `spatialpin scene`'s flags
// (dashes as underscores), so a flag the README documents reads the same here.

#include <fmt/format.h>

#include <functional>
#include <map>

#include "bindings.h"
#include "spatialpin/util/error.h"

namespace spatialpin::python {
namespace {

using Setter = std::function<void(PipelineOptions&, const py::handle&)>;

std::string Str(const py::handle& v) { return py::str(v).cast<std::string>(); }

VlmOptions VlmFromPython(const py::handle& value, const std::string& what) {
  VlmOptions o;
  if (py::isinstance<py::bool_>(value)) return o;
  if (!py::isinstance<py::dict>(value))
    throw py::type_error(fmt::format("{}: vlm: expected True or a dict of VLM options", what));
  for (const auto& [key, v] : value.cast<py::dict>()) {
    const std::string k = Str(key);
    if (k == "base_url") o.base_url = Str(v);
    else if (k == "model") o.model = Str(v);
    else if (k == "temperature") o.temperature = v.cast<double>();
    else if (k == "max_tokens") o.max_tokens = v.cast<int>();
    else if (k == "timeout") o.http.timeout_s = v.cast<double>();
    else if (k == "max_image_side") o.max_image_side = v.cast<int>();
    else if (k == "reprompts") o.reprompts = v.cast<int>();
    else if (k == "record") o.record_dir = Str(v);
    else if (k == "replay") o.replay_dir = Str(v);
    else
      throw py::type_error(fmt::format(
          "{}: vlm: unknown option '{}' (base_url, model, temperature, max_tokens, timeout, max_image_side, "
          "reprompts, record, replay)",
          what, k));
  }
  return o;
}

const std::map<std::string, Setter>& Setters() {
  static const std::map<std::string, Setter> setters = {
      {"shot_angle",
       [](PipelineOptions& o, const py::handle& v) {
         o.shot_angle = ParseShotAngle(Str(v));
         if (!o.shot_angle)
           throw Error(fmt::format("shot_angle '{}': expected horizontal, top-down or bottom-up", Str(v)));
       }},
      {"depth_lift", [](PipelineOptions& o, const py::handle& v) { o.depth_lift = v.cast<bool>(); }},
      {"icosphere_level",
       [](PipelineOptions& o, const py::handle& v) {
         o.reconstruct.templates.icosphere_level = v.cast<int>();
         if (o.reconstruct.templates.icosphere_level < 0 || o.reconstruct.templates.icosphere_level > 4)
           throw Error(fmt::format("icosphere_level {}: expected 0 to 4", o.reconstruct.templates.icosphere_level));
       }},
      {"template_alpha",
       [](PipelineOptions& o, const py::handle& v) { o.reconstruct.templates.weights.alpha = v.cast<double>(); }},
      {"template_beta",
       [](PipelineOptions& o, const py::handle& v) { o.reconstruct.templates.weights.beta = v.cast<double>(); }},
      {"template_gamma",
       [](PipelineOptions& o, const py::handle& v) { o.reconstruct.templates.weights.gamma = v.cast<double>(); }},
      {"threads", [](PipelineOptions& o, const py::handle& v) { o.reconstruct.templates.threads = v.cast<int>(); }},
      {"seed", [](PipelineOptions& o, const py::handle& v) { o.reconstruct.seed = v.cast<std::uint64_t>(); }},
      {"config", [](PipelineOptions& o, const py::handle& v) { o.config = Str(v); }},
      {"depth", [](PipelineOptions& o, const py::handle& v) { o.depth = Str(v); }},
      {"intrinsics", [](PipelineOptions& o, const py::handle& v) { o.intrinsics = Str(v); }},
      {"model_card", [](PipelineOptions& o, const py::handle& v) { o.model_card = Str(v); }},
      {"segmenter", [](PipelineOptions& o, const py::handle& v) { o.segmenter = Str(v); }},
      {"detector", [](PipelineOptions& o, const py::handle& v) { o.detector = Str(v); }},
      {"inpainter", [](PipelineOptions& o, const py::handle& v) { o.inpainter = Str(v); }},
      {"reconstructor", [](PipelineOptions& o, const py::handle& v) { o.reconstructor = Str(v); }},
      {"one_step", [](PipelineOptions& o, const py::handle& v) { o.two_step = !v.cast<bool>(); }},
      {"ablation", [](PipelineOptions& o, const py::handle& v) { o.ablation = ParseAblation(Str(v)); }},
  };
  return setters;
}

}  // namespace

PipelineOptions OptionsFromKwargs(const py::kwargs& kwargs, const std::string& what) {
  PipelineOptions o;
  for (const auto& [key, value] : kwargs) {
    const std::string k = Str(key);
    if (value.is_none()) continue;
    if (k == "vlm") {
      if (!(py::isinstance<py::bool_>(value) && !value.cast<bool>())) o.vlm = VlmFromPython(value, what);
      continue;
    }
    const auto it = Setters().find(k);
    if (it == Setters().end()) {
      std::string known = "vlm";
      for (const auto& [name, _] : Setters()) known += ", " + name;
      throw py::type_error(fmt::format("{}: unknown option '{}' (known: {})", what, k, known));
    }
    it->second(o, value);
  }
  return o;
}

}  // namespace spatialpin::python
