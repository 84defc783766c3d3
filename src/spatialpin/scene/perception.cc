#include "spatialpin/scene/perception.h"

#include <algorithm>
#include <memory>

#include <fmt/format.h>

#include "spatialpin/models/box_detector.h"
#include "spatialpin/models/inpainter.h"
#include "spatialpin/models/intrinsics_estimator.h"
#include "spatialpin/models/registry.h"
#include "spatialpin/models/segmenter.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// A frame with depth and boxes but no masks of its own is segmented by
// rgbd even when the segmenter is left at files: there is nothing to read.
bool SegmentsByDefault(const Frame& frame) {
  if (!frame.masks.empty() || frame.depth_m.empty() || !frame.camera) return false;
  return std::any_of(frame.objects.begin(), frame.objects.end(), [](const FrameObject& o) { return o.box.has_value(); });
}

std::unique_ptr<Segmenter> MakePromptedSegmenter(const PerceptionOptions& opt) {
  if (opt.segmenter.spec == "files") {
    if (!opt.detector.spec.empty())
      throw Error("--detector needs a box-prompted --segmenter (box-depth, grabcut, onnx:…, kserve:…), not files");
    return nullptr;
  }
  std::unique_ptr<Segmenter> boxes = MakeSegmenter(opt.segmenter.spec, opt.segmenter.options);
  if (opt.detector.spec.empty()) return boxes;
  return std::make_unique<TextPromptedSegmenter>(MakeBoxDetector(opt.detector.spec, opt.detector.options),
                                                 std::move(boxes));
}

}  // namespace

PerceptionOptions PerceptionFromConfig(const ModelsConfig& config) {
  PerceptionOptions p;
  p.depth = config.depth;
  p.intrinsics = config.intrinsics;
  p.segmenter = config.segmenter;
  p.inpainter = config.inpainter;
  p.detector = config.detector;
  return p;
}

Perception::Perception(const PerceptionOptions& opt)
    : options_(opt),
      segmenter_(MakePromptedSegmenter(opt)),
      rgbd_default_(opt.segmenter.spec == "files" && opt.detector.spec.empty()
                        ? MakeSegmenter("rgbd", opt.segmenter.options)
                        : nullptr),
      inpainter_(MakeInpainter(opt.inpainter.spec, opt.inpainter.options)),
      intrinsics_(opt.intrinsics.spec == "given" ? nullptr
                                                 : MakeIntrinsicsEstimator(opt.intrinsics.spec, opt.intrinsics.options)),
      depth_(opt.depth.spec == "sensor" ? nullptr : MakeDepthEstimator(opt.depth.spec, opt.depth.options)) {}

Perception::~Perception() = default;

std::optional<TwoStepResult> Perception::Apply(Frame& frame) const {
  const PerceptionOptions& opt = options_;
  if (intrinsics_) frame.camera = intrinsics_->Estimate({frame.rgb, FindFrameImage(frame.dir), frame.camera});
  if (depth_) frame.depth_m = depth_->Estimate(frame.rgb, frame.depth_m, frame.camera ? &*frame.camera : nullptr);
  const Segmenter* segmenter =
      segmenter_ ? segmenter_.get() : (rgbd_default_ && SegmentsByDefault(frame) ? rgbd_default_.get() : nullptr);
  if (!segmenter) return std::nullopt;

  TwoStepInput input;
  input.bgr = frame.rgb;
  input.depth_m = frame.depth_m;
  input.camera = frame.camera;
  const bool text = !opt.detector.spec.empty();
  for (const FrameObject& o : frame.objects) {
    const std::string description = o.description.empty() ? o.name : o.description;
    if (text && !description.empty()) input.objects.push_back({o.id, description, std::nullopt});
    if (!text && o.box) input.objects.push_back({o.id, description, o.box});
  }
  frame.masks.clear();
  frame.amodal_masks.clear();
  if (input.objects.empty()) return std::nullopt;
  if (!opt.two_step) {
    for (const ObjectPrompt& p : input.objects) {
      SegmentPrompt prompt{p.id, p.description, p.box, frame.depth_m, frame.camera, std::nullopt, {}};
      for (const ObjectPrompt& other : input.objects)
        if (other.id != p.id && other.box) prompt.other_boxes.emplace_back(other.id, *other.box);
      try {
        frame.masks[p.id] = segmenter->Segment(frame.rgb, prompt);
      } catch (const Error& e) {
        frame.mask_errors[p.id] = e.what();  // this object fails alone
      }
    }
    return std::nullopt;
  }
  TwoStepResult result = SegmentOcclusionFree(input, *segmenter, *inpainter_);
  for (const ObjectSegmentation& s : result.objects) {
    if (!s.error.empty()) {
      frame.mask_errors[s.id] = s.error;
      continue;
    }
    frame.masks[s.id] = s.occluded_mask;
    frame.amodal_masks[s.id] = s.occlusion_free_mask;
  }
  return result;
}

}  // namespace spatialpin
