#include "spatialpin/models/model_card.h"

#include <cmath>
#include <map>

#include <fmt/format.h>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "spatialpin/image/file_bytes.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

double Number(const nlohmann::json& j, const char* key, double fallback, const std::string& what) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number()) throw Error(fmt::format("{}: \"{}\" must be a number", what, key));
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) throw Error(fmt::format("{}: \"{}\" must be finite", what, key));
  return v;
}

std::array<double, 3> Triple(const nlohmann::json& j, const char* key, std::array<double, 3> fallback,
                             const std::string& what) {
  if (!j.contains(key)) return fallback;
  const auto& a = j[key];
  if (!a.is_array() || a.size() != 3)
    throw Error(fmt::format("{}: \"{}\" must be an array of 3 numbers", what, key));
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) {
    if (!a[i].is_number()) throw Error(fmt::format("{}: \"{}\" must be an array of 3 numbers", what, key));
    out[i] = a[i].get<double>();
  }
  return out;
}

std::string Text(const nlohmann::json& j, const char* key, const std::string& fallback, const std::string& what) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_string()) throw Error(fmt::format("{}: \"{}\" must be a string", what, key));
  return j[key].get<std::string>();
}

int InputSide(const nlohmann::json& j, const char* key, const std::string& what) {
  if (!j.contains(key) || !j[key].is_number_integer() || j[key].get<int64_t>() < 1 || j[key].get<int64_t>() > 8192)
    throw Error(fmt::format("{}: \"{}\" must be an integer in [1, 8192]", what, key));
  return j[key].get<int>();
}

}  // namespace

ModelCard ModelCard::FromJson(const nlohmann::json& j, const std::string& what) {
  if (!j.is_object()) throw Error(fmt::format("{}: a model card must be a JSON object", what));
  ModelCard c;
  c.input_width = InputSide(j, "input_width", what);
  c.input_height = InputSide(j, "input_height", what);
  const std::string order = Text(j, "channel_order", "rgb", what);
  if (order != "rgb" && order != "bgr")
    throw Error(fmt::format("{}: \"channel_order\" must be \"rgb\" or \"bgr\", not \"{}\"", what, order));
  c.rgb = order == "rgb";
  c.pixel_scale = Number(j, "pixel_scale", c.pixel_scale, what);
  c.mean = Triple(j, "mean", c.mean, what);
  c.std = Triple(j, "std", c.std, what);
  for (double s : c.std)
    if (!(s > 0)) throw Error(fmt::format("{}: \"std\" entries must be positive", what));
  c.input_name = Text(j, "input_name", "", what);
  c.output_name = Text(j, "output_name", "", what);

  if (!j.contains("output") || !j["output"].is_object())
    throw Error(fmt::format("{}: \"output\" must be an object with a \"kind\"", what));
  const auto& o = j["output"];
  static const std::map<std::string, OutputKind> kKinds = {{"metric_depth", OutputKind::kMetricDepth},
                                                           {"inverse_depth", OutputKind::kInverseDepth},
                                                           {"relative_depth", OutputKind::kRelativeDepth},
                                                           {"fov_v", OutputKind::kFovVertical}};
  const std::string kind = Text(o, "kind", "", what);
  const auto k = kKinds.find(kind);
  if (k == kKinds.end())
    throw Error(fmt::format("{}: \"output.kind\" must be metric_depth, inverse_depth, relative_depth or fov_v, not \"{}\"",
                            what, kind));
  c.kind = k->second;
  static const std::map<std::string, double> kDepthUnits = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}};
  static const std::map<std::string, double> kAngleUnits = {{"rad", 1.0}, {"deg", M_PI / 180}};
  const auto& units = c.IsDepth() ? kDepthUnits : kAngleUnits;
  const std::string unit = Text(o, "units", c.IsDepth() ? "m" : "deg", what);
  const auto u = units.find(unit);
  if (u == units.end())
    throw Error(fmt::format("{}: \"output.units\" \"{}\" is not {}", what, unit,
                            c.IsDepth() ? "m, cm or mm" : "deg or rad"));
  c.unit = u->second;
  c.scale = Number(o, "scale", 1.0, what);
  c.shift = Number(o, "shift", 0.0, what);
  if (c.scale == 0) throw Error(fmt::format("{}: \"output.scale\" must not be 0", what));
  c.min_depth_m = Number(o, "min_depth_m", c.min_depth_m, what);
  c.max_depth_m = Number(o, "max_depth_m", c.max_depth_m, what);
  if (!(c.max_depth_m > c.min_depth_m))
    throw Error(fmt::format("{}: \"output.max_depth_m\" must exceed \"min_depth_m\"", what));
  return c;
}

ModelCard ModelCard::Load(const std::filesystem::path& path) {
  const std::string what = "model card " + path.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadFileBytes(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON ({})", what, e.what()));
  }
  return FromJson(j, what);
}

cv::Mat ModelCard::MakeInputBlob(const cv::Mat& bgr) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("model input: expected a non-empty 8-bit BGR image");
  cv::Mat resized, fed, scaled;
  cv::resize(bgr, resized, cv::Size(input_width, input_height), 0, 0, cv::INTER_AREA);
  if (rgb) cv::cvtColor(resized, fed, cv::COLOR_BGR2RGB); else fed = resized;
  fed.convertTo(scaled, CV_32FC3, pixel_scale);
  const cv::Scalar m(mean[0], mean[1], mean[2]), s(std[0], std[1], std[2]);
  cv::subtract(scaled, m, scaled);
  cv::divide(scaled, s, scaled);
  return cv::dnn::blobFromImage(scaled);  // HWC -> 1x3xHxW, no further scaling
}

cv::Mat ModelCard::ToMetricDepth(const cv::Mat& raw, cv::Size image_size) const {
  cv::Mat out(raw.size(), CV_32F);
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x) {
      const double r = raw.at<float>(y, x);
      double d = 0;
      switch (kind) {
        case OutputKind::kMetricDepth: d = r * unit; break;
        case OutputKind::kInverseDepth: d = unit / (scale * r + shift); break;
        case OutputKind::kRelativeDepth: d = (scale * r + shift) * unit; break;
        case OutputKind::kFovVertical: break;
      }
      out.at<float>(y, x) = (std::isfinite(d) && d > 0 && d >= min_depth_m && d <= max_depth_m) ? float(d) : 0.f;
    }
  if (out.size() == image_size) return out;
  // Nearest keeps invalid pixels from bleeding into valid ones as fake depth.
  cv::Mat resized;
  cv::resize(out, resized, image_size, 0, 0, cv::INTER_NEAREST);
  return resized;
}

double ModelCard::ToFovRadians(double raw, const std::string& what) const {
  const double fov = (scale * raw + shift) * unit;
  if (!std::isfinite(fov) || fov <= 0 || fov >= M_PI)
    throw Error(fmt::format("{}: vertical FOV {} rad (raw {}) is outside (0, pi)", what, fov, raw));
  return fov;
}

std::filesystem::path CardPathFor(const std::filesystem::path& model_path) {
  std::filesystem::path appended = model_path;
  appended += ".json";
  if (std::filesystem::exists(appended)) return appended;
  std::filesystem::path replaced = model_path;
  replaced.replace_extension(".json");
  if (std::filesystem::exists(replaced)) return replaced;
  throw Error(fmt::format("model {}: no model card (looked for {} and {})", model_path.string(), appended.string(),
                          replaced.string()));
}

}  // namespace spatialpin
