#include "spatialpin/scene/perception.h"

#include <memory>

#include <fmt/format.h>

#include "spatialpin/models/backends/box_depth_segmenter.h"
#include "spatialpin/models/backends/grabcut_segmenter.h"
#include "spatialpin/models/backends/opencv_inpainter.h"
#include "spatialpin/models/intrinsics_estimator.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

std::unique_ptr<Segmenter> MakeSegmenter(const std::string& name) {
  if (name == "box-depth") return std::make_unique<BoxDepthSegmenter>();
  if (name == "grabcut") return std::make_unique<GrabCutSegmenter>();
  throw Error(fmt::format("--segmenter '{}': expected files, box-depth or grabcut", name));
}

std::unique_ptr<Inpainter> MakeInpainter(const std::string& name) {
  if (name == "telea") return std::make_unique<OpenCvInpainter>(OpenCvInpainter::Method::kTelea);
  if (name == "navier-stokes") return std::make_unique<OpenCvInpainter>(OpenCvInpainter::Method::kNavierStokes);
  throw Error(fmt::format("--inpainter '{}': expected telea or navier-stokes", name));
}

std::filesystem::path RgbPath(const Frame& frame) {
  for (const char* name : {"rgb.jpg", "rgb.jpeg", "rgb.png"})
    if (std::filesystem::exists(frame.dir / name)) return frame.dir / name;
  return {};
}

}  // namespace

std::optional<TwoStepResult> ApplyPerception(Frame& frame, const PerceptionOptions& opt) {
  const std::unique_ptr<Segmenter> segmenter = opt.segmenter == "files" ? nullptr : MakeSegmenter(opt.segmenter);
  const std::unique_ptr<Inpainter> inpainter = MakeInpainter(opt.inpainter);
  // "given" and "sensor" keep what LoadFrame read (already validated).
  if (opt.intrinsics != "given")
    frame.camera = MakeIntrinsicsEstimator(opt.intrinsics, opt.models)->Estimate({frame.rgb, RgbPath(frame), frame.camera});
  if (opt.depth != "sensor")
    frame.depth_m = MakeDepthEstimator(opt.depth, opt.models)
                        ->Estimate(frame.rgb, frame.depth_m, frame.camera ? &*frame.camera : nullptr);
  if (!segmenter) return std::nullopt;

  TwoStepInput input;
  input.bgr = frame.rgb;
  input.depth_m = frame.depth_m;
  input.camera = frame.camera;
  for (const FrameObject& o : frame.objects)
    if (o.box) input.objects.push_back({o.id, o.description.empty() ? o.name : o.description, o.box});
  frame.masks.clear();
  frame.amodal_masks.clear();
  if (input.objects.empty()) return std::nullopt;
  if (!opt.two_step) {
    for (const ObjectPrompt& p : input.objects) {
      SegmentPrompt prompt{p.id, p.description, p.box, frame.depth_m, frame.camera, std::nullopt};
      frame.masks[p.id] = segmenter->Segment(frame.rgb, prompt);
    }
    return std::nullopt;
  }
  TwoStepResult result = SegmentOcclusionFree(input, *segmenter, *inpainter);
  for (const ObjectSegmentation& s : result.objects) {
    frame.masks[s.id] = s.occluded_mask;
    frame.amodal_masks[s.id] = s.occlusion_free_mask;
  }
  return result;
}

}  // namespace spatialpin
