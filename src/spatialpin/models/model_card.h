#pragma once

#include <array>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace spatialpin {

// What a model's raw output means.
enum class OutputKind {
  kMetricDepth,    // depth = out * unit
  kInverseDepth,   // depth = unit / (scale * out + shift)
  kRelativeDepth,  // depth = (scale * out + shift) * unit
  kFovVertical,    // one value: vertical field of view, in `units` (deg | rad)
};

// The JSON card that travels with a model and says how to feed it and read
// its output, e.g.
//   {"input_width": 518, "input_height": 518, "channel_order": "rgb",
//    "pixel_scale": 0.00392157, "mean": [0.485, 0.456, 0.406], "std": [0.229, 0.224, 0.225],
//    "input_name": "image", "output_name": "depth",
//    "output": {"kind": "metric_depth" | "inverse_depth" | "relative_depth" | "fov_v",
//               "units": "m" | "cm" | "mm" | "deg" | "rad", "scale": 1, "shift": 0,
//               "min_depth_m": 0, "max_depth_m": 1e9}}
// Only "input_width", "input_height" and "output.kind" are required.
struct ModelCard {
  int input_width = 0, input_height = 0;
  bool rgb = true;                 // channel order fed to the model
  double pixel_scale = 1.0 / 255;  // applied to 8-bit values before mean/std
  std::array<double, 3> mean{0, 0, 0}, std{1, 1, 1};  // in the fed channel order
  std::string input_name, output_name;  // empty: the model's first
  OutputKind kind = OutputKind::kMetricDepth;
  double unit = 1.0;  // metres per output unit (depth) or radians per unit (fov)
  double scale = 1.0, shift = 0.0;
  double min_depth_m = 0.0, max_depth_m = 1e9;  // outside = invalid

  // Parses and validates; `what` names the card in errors.
  static ModelCard FromJson(const nlohmann::json& j, const std::string& what);
  static ModelCard Load(const std::filesystem::path& path);

  // The NCHW float blob (1x3xHxW) for an 8-bit BGR image: resized to the
  // input size, reordered, scaled and normalised.
  cv::Mat MakeInputBlob(const cv::Mat& bgr) const;
  // Raw HxW output -> CV_32F metres resized to `image_size`; non-finite,
  // non-positive or out-of-range depth becomes 0 (invalid).
  cv::Mat ToMetricDepth(const cv::Mat& raw, cv::Size image_size) const;
  // Raw scalar -> vertical FOV in radians; throws naming `what` unless in (0, pi).
  double ToFovRadians(double raw, const std::string& what) const;
  bool IsDepth() const { return kind != OutputKind::kFovVertical; }
};

// The card beside a model: PATH.json when it exists, else PATH with its
// extension replaced by .json. Throws naming the model when neither exists.
std::filesystem::path CardPathFor(const std::filesystem::path& model_path);

}  // namespace spatialpin
