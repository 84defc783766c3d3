#include "spatialpin/util/json_file.h"
#include "spatialpin/models/model_card.h"

#include <cmath>
#include <map>

#include <fmt/format.h>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "spatialpin/util/file_bytes.h"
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

std::vector<std::string> Names(const nlohmann::json& j, const char* key, const std::string& what) {
  if (!j.contains(key)) return {};
  const auto& a = j[key];
  std::vector<std::string> out;
  if (a.is_array())
    for (const auto& e : a)
      if (e.is_string() && !e.get<std::string>().empty()) out.push_back(e.get<std::string>());
  if (!a.is_array() || out.size() != a.size() || out.empty())
    throw Error(fmt::format("{}: \"{}\" must be a non-empty array of names", what, key));
  return out;
}

int RoundUp(int v, int multiple) { return (v + multiple - 1) / multiple * multiple; }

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

  c.model_path = Text(j, "model", "", what);
  c.box_input_name = Text(j, "box_input_name", c.box_input_name, what);
  c.mask_input_name = Text(j, "mask_input_name", c.mask_input_name, what);
  c.text_input_name = Text(j, "text_input_name", c.text_input_name, what);
  static const std::map<std::string, BoxFormat> kBoxFormats = {
      {"xyxy", BoxFormat::kXyxy}, {"xywh", BoxFormat::kXywh}, {"cxcywh", BoxFormat::kCxcywh},
      {"corners", BoxFormat::kCorners}};
  const std::string box_format = Text(j, "box_format", "xyxy", what);
  if (!kBoxFormats.count(box_format))
    throw Error(fmt::format("{}: \"box_format\" must be xyxy, xywh, cxcywh or corners, not \"{}\"", what, box_format));
  c.box_format = kBoxFormats.at(box_format);
  if (j.contains("box_normalized")) {
    if (!j["box_normalized"].is_boolean()) throw Error(fmt::format("{}: \"box_normalized\" must be true or false", what));
    c.box_normalized = j["box_normalized"].get<bool>();
  }
  c.mask_hole_value = float(Number(j, "mask_hole_value", 1, what));
  if (c.mask_hole_value != 0 && c.mask_hole_value != 1)
    throw Error(fmt::format("{}: \"mask_hole_value\" must be 1 (fill where 1) or 0 (fill where 0)", what));

  static const std::map<std::string, ResizeMode> kResize = {
      {"stretch", ResizeMode::kStretch}, {"keep_aspect", ResizeMode::kKeepAspect},
      {"long_side_pad", ResizeMode::kLongSidePad}, {"letterbox", ResizeMode::kLetterbox}, {"native", ResizeMode::kNative}};
  const std::string resize = Text(j, "resize", "stretch", what);
  if (!kResize.count(resize))
    throw Error(fmt::format("{}: \"resize\" must be stretch, keep_aspect, long_side_pad, letterbox or native, not \"{}\"",
                            what, resize));
  c.resize = kResize.at(resize);
  if (j.contains("multiple_of") &&
      (!j["multiple_of"].is_number_integer() || j["multiple_of"].get<int64_t>() < 1 || j["multiple_of"].get<int64_t>() > 1024))
    throw Error(fmt::format("{}: \"multiple_of\" must be an integer in [1, 1024]", what));
  c.multiple_of = j.value("multiple_of", 1);
  const std::string pad = Text(j, "pad", "zero", what);
  if (pad != "zero" && pad != "reflect") throw Error(fmt::format("{}: \"pad\" must be \"zero\" or \"reflect\"", what));
  c.pad_reflect = pad == "reflect";
  c.inputs = Names(j, "inputs", what);
  c.outputs = Names(j, "outputs", what);
  c.box_labels_name = Text(j, "box_labels_name", "", what);
  if (j.contains("box_shape")) {
    const auto& a = j["box_shape"];
    int product = 1;
    bool ok = a.is_array() && !a.empty() && a.size() <= 4;
    for (const auto& e : ok ? a : nlohmann::json::array()) {
      ok = ok && e.is_number_integer() && e.get<int>() >= 1 && e.get<int>() <= 4;
      if (ok) c.box_shape.push_back(e.get<int>()), product *= e.get<int>();
    }
    if (!ok || product != 4 || (c.box_format == BoxFormat::kCorners && c.box_shape.back() != 2))
      throw Error(fmt::format("{}: \"box_shape\" must be up to 4 dimensions holding the 4 box numbers{}", what,
                              c.box_format == BoxFormat::kCorners ? ", the last 2 (x, y)" : ""));
  }
  if (j.contains("decoder")) {
    const auto& d = j["decoder"];
    const std::string dw = what + ": \"decoder\"";
    if (!d.is_object()) throw Error(dw + " must be an object with a \"model\"");
    c.decoder_path = Text(d, "model", "", dw);
    if (c.decoder_path.empty()) throw Error(dw + ": \"model\" must name the decoder file");
    c.decoder_inputs = Names(d, "inputs", dw);
    c.decoder_outputs = Names(d, "outputs", dw);
  }
  c.crop_margin = Number(j, "crop_margin", 0, what);
  if (c.crop_margin < 0 || c.crop_margin > 100) throw Error(fmt::format("{}: \"crop_margin\" must be in [0, 100]", what));
  if (j.contains("tokenizer")) {
    const auto& t = j["tokenizer"];
    const std::string tw = what + ": \"tokenizer\"";
    if (!t.is_object()) throw Error(tw + " must be an object with \"vocab\" and \"merges\"");
    c.vocab_path = Text(t, "vocab", "", tw);
    c.merges_path = Text(t, "merges", "", tw);
    if (c.vocab_path.empty() || c.merges_path.empty()) throw Error(tw + ": \"vocab\" and \"merges\" must name files");
    if (t.contains("context_length") && (!t["context_length"].is_number_integer() || t["context_length"].get<int>() < 2 ||
                                         t["context_length"].get<int>() > 4096))
      throw Error(tw + ": \"context_length\" must be an integer in [2, 4096]");
    c.context_length = t.value("context_length", c.context_length);
    if (t.contains("pad_id") && !t["pad_id"].is_number_integer()) throw Error(tw + ": \"pad_id\" must be an integer");
    c.pad_id = t.value("pad_id", c.pad_id);
  }
  c.text_ids_name = Text(j, "text_ids_name", c.text_ids_name, what);
  c.text_mask_name = Text(j, "text_mask_name", c.text_mask_name, what);

  if (!j.contains("output") || !j["output"].is_object())
    throw Error(fmt::format("{}: \"output\" must be an object with a \"kind\"", what));
  const auto& o = j["output"];
  static const std::map<std::string, OutputKind> kKinds = {
      {"metric_depth", OutputKind::kMetricDepth}, {"inverse_depth", OutputKind::kInverseDepth},
      {"relative_depth", OutputKind::kRelativeDepth}, {"fov_v", OutputKind::kFovVertical},
      {"mask", OutputKind::kMask}, {"image", OutputKind::kImage}, {"boxes", OutputKind::kBoxes}};
  const std::string kind = Text(o, "kind", "", what);
  const auto k = kKinds.find(kind);
  if (k == kKinds.end())
    throw Error(fmt::format("{}: \"output.kind\" must be metric_depth, inverse_depth, relative_depth, fov_v, mask, "
                            "image or boxes, not \"{}\"",
                            what, kind));
  c.kind = k->second;
  if (c.IsDepth() || c.kind == OutputKind::kFovVertical) {
    static const std::map<std::string, double> kDepthUnits = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}};
    static const std::map<std::string, double> kAngleUnits = {{"rad", 1.0}, {"deg", M_PI / 180}};
    const auto& units = c.IsDepth() ? kDepthUnits : kAngleUnits;
    const std::string unit = Text(o, "units", c.IsDepth() ? "m" : "deg", what);
    const auto u = units.find(unit);
    if (u == units.end())
      throw Error(fmt::format("{}: \"output.units\" \"{}\" is not {}", what, unit,
                              c.IsDepth() ? "m, cm or mm" : "deg or rad"));
    c.unit = u->second;
  }
  // An image output undoes the input's pixel scale unless told otherwise.
  c.scale = Number(o, "scale", c.kind == OutputKind::kImage ? 1.0 / c.pixel_scale : 1.0, what);
  c.shift = Number(o, "shift", 0.0, what);
  if (c.scale == 0) throw Error(fmt::format("{}: \"output.scale\" must not be 0", what));
  c.min_depth_m = Number(o, "min_depth_m", c.min_depth_m, what);
  c.max_depth_m = Number(o, "max_depth_m", c.max_depth_m, what);
  if (!(c.max_depth_m > c.min_depth_m))
    throw Error(fmt::format("{}: \"output.max_depth_m\" must exceed \"min_depth_m\"", what));
  const std::string activation = Text(o, "activation", "logits", what);
  if (activation != "logits" && activation != "probability")
    throw Error(fmt::format("{}: \"output.activation\" must be \"logits\" or \"probability\"", what));
  c.mask_logits = activation == "logits";
  c.mask_threshold = Number(o, "threshold", c.mask_threshold, what);
  if (!(c.mask_threshold > 0 && c.mask_threshold < 1))
    throw Error(fmt::format("{}: \"output.threshold\" must be a probability in (0, 1)", what));
  const std::string out_order = Text(o, "channel_order", c.rgb ? "rgb" : "bgr", what);
  if (out_order != "rgb" && out_order != "bgr")
    throw Error(fmt::format("{}: \"output.channel_order\" must be \"rgb\" or \"bgr\"", what));
  c.output_rgb = out_order == "rgb";
  c.boxes_name = Text(o, "boxes_name", c.boxes_name, what);
  c.scores_name = Text(o, "scores_name", c.scores_name, what);
  c.min_score = Number(o, "min_score", c.min_score, what);
  c.masks_name = Text(o, "masks_name", "", what);
  c.select_by = Text(o, "select_by", "", what);
  // Detector scores are read as they come unless the card says they are logits.
  c.score_logits = c.kind == OutputKind::kBoxes && o.contains("activation") && c.mask_logits;
  return c;
}

ModelCard ModelCard::Load(const std::filesystem::path& path) {
  const std::string what = "model card " + path.string();
  ModelCard card = FromJson(ReadJsonFile(path, what), what);
  const auto base = path.parent_path();
  const auto resolve = [&](std::string& p) {
    if (!p.empty() && std::filesystem::path(p).is_relative()) p = (base / p).string();
  };
  resolve(card.model_path);
  resolve(card.decoder_path);
  resolve(card.vocab_path);
  resolve(card.merges_path);
  return card;
}

cv::Rect InputLayout::ContentIn(cv::Size map_size) const {
  const double fx = double(map_size.width) / canvas.width, fy = double(map_size.height) / canvas.height;
  const cv::Point tl(int(std::lround(offset.x * fx)), int(std::lround(offset.y * fy)));
  const cv::Point br(int(std::lround((offset.x + content.width) * fx)), int(std::lround((offset.y + content.height) * fy)));
  const cv::Rect r = cv::Rect(tl, br) & cv::Rect(cv::Point(0, 0), map_size);
  return r.empty() ? cv::Rect(cv::Point(0, 0), map_size) : r;
}

InputLayout ModelCard::LayoutFor(cv::Size image) const {
  if (image.width < 1 || image.height < 1) throw Error("model input: empty image");
  InputLayout l;
  const int m = multiple_of;
  const double w = image.width, h = image.height;
  switch (resize) {
    case ResizeMode::kStretch:
      l.content = l.canvas = cv::Size(RoundUp(input_width, m), RoundUp(input_height, m));
      break;
    case ResizeMode::kKeepAspect: {
      // Both sides at least the input size, each a multiple (rounded up, so never below).
      const double s = std::max(input_width / w, input_height / h);
      l.content = l.canvas = cv::Size(RoundUp(int(std::lround(w * s)), m), RoundUp(int(std::lround(h * s)), m));
      break;
    }
    case ResizeMode::kNative: {
      const double s = std::min(1.0, std::min(input_width / w, input_height / h));
      l.content = cv::Size(std::max(1, int(std::lround(w * s))), std::max(1, int(std::lround(h * s))));
      l.canvas = cv::Size(RoundUp(l.content.width, m), RoundUp(l.content.height, m));
      break;
    }
    case ResizeMode::kLongSidePad:
    case ResizeMode::kLetterbox: {
      const double s = std::min(input_width / w, input_height / h);
      l.content = cv::Size(std::max(1, int(std::lround(w * s))), std::max(1, int(std::lround(h * s))));
      l.canvas = cv::Size(RoundUp(input_width, m), RoundUp(input_height, m));
      if (resize == ResizeMode::kLetterbox)
        l.offset = cv::Point((l.canvas.width - l.content.width) / 2, (l.canvas.height - l.content.height) / 2);
      break;
    }
  }
  l.sx = l.content.width / w;
  l.sy = l.content.height / h;
  return l;
}

cv::Mat ModelCard::MakeInputBlob(const cv::Mat& bgr) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("model input: expected a non-empty 8-bit BGR image");
  const InputLayout l = LayoutFor(bgr.size());
  cv::Mat resized, fed, scaled;
  if (l.content == bgr.size()) {
    resized = bgr;
  } else {
    cv::resize(bgr, resized, l.content, 0, 0, cv::INTER_AREA);
  }
  const int right = l.canvas.width - l.content.width - l.offset.x, bottom = l.canvas.height - l.content.height - l.offset.y;
  if (pad_reflect && (right || bottom || l.offset.x || l.offset.y))
    cv::copyMakeBorder(resized, resized, l.offset.y, bottom, l.offset.x, right, cv::BORDER_REFLECT_101);
  if (rgb) cv::cvtColor(resized, fed, cv::COLOR_BGR2RGB); else fed = resized;
  fed.convertTo(scaled, CV_32FC3, pixel_scale);
  const cv::Scalar m(mean[0], mean[1], mean[2]), s(std[0], std[1], std[2]);
  cv::subtract(scaled, m, scaled);
  cv::divide(scaled, s, scaled);
  // Zero padding comes after normalisation, as SAM pads its normalised tensor.
  if (scaled.size() != l.canvas)
    cv::copyMakeBorder(scaled, scaled, l.offset.y, bottom, l.offset.x, right, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return cv::dnn::blobFromImage(scaled);  // HWC -> 1x3xHxW, no further scaling
}

cv::Mat ModelCard::ToMetricDepth(const cv::Mat& full, cv::Size image_size) const {
  const cv::Mat raw = full(LayoutFor(image_size).ContentIn(full.size()));
  cv::Mat out(raw.size(), CV_32F);
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x) {
      const double r = raw.at<float>(y, x);
      double d = 0;
      switch (kind) {
        case OutputKind::kMetricDepth: d = r * unit; break;
        case OutputKind::kInverseDepth: d = unit / (scale * r + shift); break;
        case OutputKind::kRelativeDepth: d = (scale * r + shift) * unit; break;
        default: break;  // not a depth kind: IsDepth() callers only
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

std::string ModelCard::KindName() const {
  switch (kind) {
    case OutputKind::kMetricDepth: return "metric_depth";
    case OutputKind::kInverseDepth: return "inverse_depth";
    case OutputKind::kRelativeDepth: return "relative_depth";
    case OutputKind::kFovVertical: return "fov_v";
    case OutputKind::kMask: return "mask";
    case OutputKind::kImage: return "image";
    case OutputKind::kBoxes: return "boxes";
  }
  return "?";
}

cv::Mat ModelCard::BoxToModel(const cv::Rect& box, cv::Size image_size) const {
  // Corners in model-input pixels (continuous coordinates: a box covers [x, x + w)).
  const InputLayout l = LayoutFor(image_size);
  double x0 = box.x * l.sx + l.offset.x, y0 = box.y * l.sy + l.offset.y;
  double x1 = (box.x + box.width) * l.sx + l.offset.x, y1 = (box.y + box.height) * l.sy + l.offset.y;
  if (box_normalized) {
    x0 /= l.canvas.width, x1 /= l.canvas.width, y0 /= l.canvas.height, y1 /= l.canvas.height;
  }
  const std::vector<int> shape =
      !box_shape.empty() ? box_shape : box_format == BoxFormat::kCorners ? std::vector<int>{1, 2, 2} : std::vector<int>{1, 4};
  cv::Mat v(int(shape.size()), shape.data(), CV_32F);
  float* p = v.ptr<float>();
  switch (box_format) {
    case BoxFormat::kCorners:
    case BoxFormat::kXyxy: p[0] = float(x0), p[1] = float(y0), p[2] = float(x1), p[3] = float(y1); break;
    case BoxFormat::kXywh: p[0] = float(x0), p[1] = float(y0), p[2] = float(x1 - x0), p[3] = float(y1 - y0); break;
    case BoxFormat::kCxcywh:
      p[0] = float((x0 + x1) / 2), p[1] = float((y0 + y1) / 2), p[2] = float(x1 - x0), p[3] = float(y1 - y0);
      break;
  }
  return v;
}

cv::Rect ModelCard::BoxFromModel(const float* p, cv::Size image_size) const {
  double x0 = p[0], y0 = p[1], x1 = p[2], y1 = p[3];
  if (box_format == BoxFormat::kXywh) x1 = x0 + p[2], y1 = y0 + p[3];
  if (box_format == BoxFormat::kCxcywh) x0 = p[0] - p[2] / 2, y0 = p[1] - p[3] / 2, x1 = p[0] + p[2] / 2, y1 = p[1] + p[3] / 2;
  const InputLayout l = LayoutFor(image_size);
  const double nx = box_normalized ? l.canvas.width : 1, ny = box_normalized ? l.canvas.height : 1;
  const auto ix = [&](double x) { return int(std::lround((x * nx - l.offset.x) / l.sx)); };
  const auto iy = [&](double y) { return int(std::lround((y * ny - l.offset.y) / l.sy)); };
  // Nearest pixel corners: float boxes carry rounding noise either way.
  const cv::Point tl(ix(x0), iy(y0)), br(ix(x1), iy(y1));
  return cv::Rect(tl, br) & cv::Rect(cv::Point(0, 0), image_size);
}

cv::Mat ModelCard::MakeMaskBlob(const cv::Mat& mask) const {
  if (mask.empty() || mask.type() != CV_8UC1) throw Error("model mask input: expected a non-empty 8-bit mask");
  const InputLayout l = LayoutFor(mask.size());
  cv::Mat resized;
  // Downscaling by area averaging: a model pixel is a hole when its image
  // pixels hold any appreciable hole, so thin holes survive.
  if (l.content == mask.size()) {
    resized = mask;
  } else {
    cv::resize(mask, resized, l.content, 0, 0, mask.cols >= l.content.width ? cv::INTER_AREA : cv::INTER_NEAREST);
  }
  // Padding is never a hole.
  cv::Mat fed(l.canvas, CV_32F, cv::Scalar(1 - mask_hole_value));
  for (int y = 0; y < resized.rows; ++y)
    for (int x = 0; x < resized.cols; ++x)
      fed.at<float>(y + l.offset.y, x + l.offset.x) = resized.at<uchar>(y, x) ? mask_hole_value : 1 - mask_hole_value;
  const int dims[] = {1, 1, l.canvas.height, l.canvas.width};
  return cv::Mat(4, dims, CV_32F, fed.data).clone();
}

cv::Mat ModelCard::ToMask(const cv::Mat& raw, cv::Size image_size) const {
  cv::Mat resized;
  cv::resize(raw(LayoutFor(image_size).ContentIn(raw.size())), resized, image_size, 0, 0, cv::INTER_LINEAR);
  // sigmoid(l) > t  <=>  l > log(t / (1 - t))
  const double cut = mask_logits ? std::log(mask_threshold / (1 - mask_threshold)) : mask_threshold;
  cv::Mat mask = resized > cut;  // NaN compares false: outside
  return mask;
}

cv::Mat ModelCard::ToBgr(const cv::Mat& raw, int h, int w, cv::Size image_size) const {
  std::vector<cv::Mat> planes;
  for (int c = 0; c < 3; ++c) {
    cv::Mat plane(h, w, CV_32F, const_cast<float*>(raw.ptr<float>()) + size_t(c) * h * w), eight;
    plane.convertTo(eight, CV_8U, scale, shift);  // saturating; NaN becomes 0
    planes.push_back(eight);
  }
  if (output_rgb) std::swap(planes[0], planes[2]);
  cv::Mat merged, resized;
  cv::merge(planes, merged);
  const cv::Mat bgr = merged(LayoutFor(image_size).ContentIn(merged.size()));
  if (bgr.size() == image_size) return bgr.clone();
  cv::resize(bgr, resized, image_size, 0, 0, cv::INTER_LINEAR);
  return resized;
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
