#pragma once

// Questions put to the VLM in one request, outside the progressive-prompting
// conversation: the VLM-alone baseline, and two-image questions (IrSD) with
// both scenes' spatial context.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/models/vlm.h"
#include "spatialpin/reason/reply_parsers.h"
#include "spatialpin/reason/scene_compare.h"
#include "spatialpin/reason/vlm_pipeline.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

// The paper's "VLM alone" baseline: the image (or the before and after
// images of a two-image question) and the question, no 3D context.
VlmAnswer AskImageOnly(const Vlm& vlm, const std::vector<cv::Mat>& bgr_images, const std::string& question,
                       const VlmPipelineOptions& options);

// IrSD through the VLM: both images, each scene's spatial-context text and
// ChangeContextText(change) (the object correspondence and the camera
// change), then the question.
VlmAnswer AskAboutChange(const Vlm& vlm, const cv::Mat& bgr_a, const Scene& a, const cv::Mat& bgr_b, const Scene& b,
                         const SceneChange& change, const std::string& question, const VlmPipelineOptions& options);

// Which object of A is which of B (and which appeared or disappeared), and
// the camera's move and turn between the shots, in cm and degrees. Object
// motion is left out: that is what the questions ask.
std::string ChangeContextText(const SceneChange& change);

}  // namespace spatialpin
