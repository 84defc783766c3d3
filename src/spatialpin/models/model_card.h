#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace spatialpin {

// What a model's raw output means.
enum class OutputKind {
  kMetricDepth,    // depth = out * unit
  kInverseDepth,   // depth = unit / (scale * out + shift)
  kRelativeDepth,  // depth = (scale * out + shift) * unit
  kFovVertical,    // one value: vertical field of view, in `units` (deg | rad)
  kMask,           // box-prompted segmenter: 1x1xhxw mask logits or probabilities over the model input
  kImage,          // inpainter: 1x3xhxw image; 8-bit value = scale * out + shift
  kBoxes,          // text-prompted detector: Nx4 boxes and N scores for the text input
};

// How a box is written as 4 numbers, in the model input's pixel frame
// (input_width x input_height), or divided by that size when normalised.
// kCorners: the two corners as points, 1x2x2 ([x0, y0], [x1, y1]), with
// labels 2 and 3 fed beside them, as SAM's prompt encoder takes a box.
enum class BoxFormat { kXyxy, kXywh, kCxcywh, kCorners };

// How the image becomes the model input (the canvas):
//   stretch       to input_width x input_height;
//   keep_aspect   scaled so both sides reach at least the input size (Depth Anything's "lower bound");
//   long_side_pad scaled so the image fits the input size, padded right and bottom (SAM);
//   letterbox     the same, centred;
//   native        the image's own size, scaled down only to fit the input size (LaMa on a crop).
// Every side is then rounded up to "multiple_of" (by padding the padded kinds, by scaling the others).
enum class ResizeMode { kStretch, kKeepAspect, kLongSidePad, kLetterbox, kNative };

// Where the image lands in the model input: content pixels are image pixels
// scaled by (sx, sy) and shifted by `offset`; the rest of the canvas is padding.
struct InputLayout {
  double sx = 1, sy = 1;
  cv::Point offset;
  cv::Size content, canvas;
  // The content's part of a map that covers the canvas at `map_size`.
  cv::Rect ContentIn(cv::Size map_size) const;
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
//
// Segmenters, inpainters and detectors take a second input and read their
// output differently (docs: README "Perception backends"):
//   "box_input_name": "box", "box_format": "xyxy" | "xywh" | "cxcywh", "box_normalized": false,
//   "mask_input_name": "mask", "mask_hole_value": 1 (the value fed where to fill; 0 elsewhere, or
//                                                    the reverse with 0),
//   "text_input_name": "text",
//   "output": {"kind": "mask", "activation": "logits" | "probability", "threshold": 0.5}
//   "output": {"kind": "image", "channel_order": "rgb", "scale": 1/pixel_scale, "shift": 0}
//   "output": {"kind": "boxes", "boxes_name": "boxes", "scores_name": "scores", "min_score": 0.3}
// An ONNX or TorchScript model may also be named by its card: "model":
// "sam_box.onnx" (relative to the card's folder).
//
// Real exports (docs: README "Models in-process"):
//   "resize": "stretch" | "keep_aspect" | "long_side_pad" | "letterbox" | "native", "multiple_of": 14,
//   "pad": "zero" | "reflect"  (padding of the padded kinds: zero after normalisation, or mirrored pixels),
//   "inputs": ["image", "mask"]  (positional order of a TorchScript model's arguments, by name),
//   "outputs": ["masks", "iou_predictions"]  (names for a tuple output, in order),
//   "box_labels_name": "point_labels", "box_shape": [1, 1, 2, 2]  (SAM-family box prompts),
//   "decoder": {"model": "decoder.pt", "inputs": [...], "outputs": [...]}  (SAM: the image is encoded
//              once and the decoder runs per box on the encoder's outputs, fed by name),
//   "crop_margin": 1.0  (inpainter: run on the hole's box grown by this many box sizes, not the image),
//   "tokenizer": {"vocab": "vocab.json", "merges": "merges.txt", "context_length": 16, "pad_id": 0},
//   "text_ids_name": "input_ids", "text_mask_name": "attention_mask",
//   "output": {"kind": "mask", "masks_name": "masks", "select_by": "iou_predictions"}
//   "output": {"kind": "boxes", "boxes_name": "pred_boxes", "scores_name": "logits", "activation": "logits"}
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
  std::string model_path;  // "model", resolved against the card's folder; empty when absent

  // Second inputs and their conventions (segmenter, inpainter, detector).
  std::string box_input_name = "box", mask_input_name = "mask", text_input_name = "text";
  BoxFormat box_format = BoxFormat::kXyxy;
  bool box_normalized = false;
  float mask_hole_value = 1;
  // Outputs: mask threshold (a probability; logits pass a sigmoid first),
  // image channel order, detector output names and score cut.
  bool mask_logits = true;
  double mask_threshold = 0.5;
  bool output_rgb = true;
  std::string boxes_name = "boxes", scores_name = "scores";
  double min_score = 0.3;

  // Real exports: geometry, positional inputs and outputs, SAM's decoder,
  // the inpainter's crop, the detector's tokenizer (see above).
  ResizeMode resize = ResizeMode::kStretch;
  int multiple_of = 1;
  bool pad_reflect = false;
  std::vector<std::string> inputs, outputs;
  std::string box_labels_name;
  std::vector<int> box_shape;
  std::string decoder_path;
  std::vector<std::string> decoder_inputs, decoder_outputs;
  double crop_margin = 0;
  std::string masks_name, select_by;
  std::string vocab_path, merges_path;
  int context_length = 16;
  int64_t pad_id = 0;
  std::string text_ids_name = "input_ids", text_mask_name = "attention_mask";
  bool score_logits = false;  // detector scores are logits (a sigmoid first)

  // Parses and validates; `what` names the card in errors.
  static ModelCard FromJson(const nlohmann::json& j, const std::string& what);
  // Relative "model" paths resolve against the card's folder.
  static ModelCard Load(const std::filesystem::path& path);

  // Where an image of `image_size` lands in the model input.
  InputLayout LayoutFor(cv::Size image_size) const;
  // The NCHW float blob (1x3xHxW) for an 8-bit BGR image: laid out as
  // LayoutFor says, reordered, scaled and normalised.
  cv::Mat MakeInputBlob(const cv::Mat& bgr) const;
  // Raw HxW output -> CV_32F metres resized to `image_size`; non-finite,
  // non-positive or out-of-range depth becomes 0 (invalid).
  cv::Mat ToMetricDepth(const cv::Mat& raw, cv::Size image_size) const;
  // Raw scalar -> vertical FOV in radians; throws naming `what` unless in (0, pi).
  double ToFovRadians(double raw, const std::string& what) const;
  bool IsDepth() const {
    return kind == OutputKind::kMetricDepth || kind == OutputKind::kInverseDepth || kind == OutputKind::kRelativeDepth;
  }
  // Image-pixel box -> the 4 numbers fed to the model (1x4 CV_32F, or
  // box_shape), and back from 4 numbers.
  cv::Mat BoxToModel(const cv::Rect& box, cv::Size image_size) const;
  cv::Rect BoxFromModel(const float* v, cv::Size image_size) const;
  // Image-sized CV_8U mask (nonzero = fill) -> 1x1xHxW blob of
  // mask_hole_value / 1 - mask_hole_value at the input size.
  cv::Mat MakeMaskBlob(const cv::Mat& mask) const;
  // Raw hxw mask output (over the canvas) -> CV_8U 0/255 mask of
  // `image_size` (the content's part is resized before the threshold, so
  // edges stay smooth).
  cv::Mat ToMask(const cv::Mat& raw, cv::Size image_size) const;
  // Raw 3xhxw image output (planar) -> CV_8UC3 BGR of `image_size`.
  cv::Mat ToBgr(const cv::Mat& raw_planar, int h, int w, cv::Size image_size) const;
  // The kind's name as cards write it ("mask"), for messages.
  std::string KindName() const;
};

// The card beside a model: PATH.json when it exists, else PATH with its
// extension replaced by .json. Throws naming the model when neither exists.
std::filesystem::path CardPathFor(const std::filesystem::path& model_path);

}  // namespace spatialpin
