#include "spatialpin/models/backends/reconstructors.h"

#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

Reconstruction FileReconstructor::Reconstruct(const ReconstructionInput& input) const {
  if (input.mesh_path.empty()) {
    if (fallback_) return fallback_->Reconstruct(input);
    throw Error(fmt::format("file reconstructor: object {} has no mesh file (meshes/obj_{}.ply|obj|glb)",
                            input.object_id, input.object_id));
  }
  return {ReadMesh(input.mesh_path, MeshUnits::kAuto), false, "given"};
}

std::string EncodeObjectCrop(const ReconstructionInput& input, double margin) {
  if (input.bgr.empty() || input.bgr.type() != CV_8UC3 || input.mask.size() != input.bgr.size() ||
      input.mask.type() != CV_8UC1)
    throw Error(fmt::format("object {} crop: expected an 8-bit BGR image and a mask of its size", input.object_id));
  const cv::Rect box = cv::boundingRect(input.mask);
  if (box.empty()) throw Error(fmt::format("object {} crop: the mask is empty", input.object_id));
  const int mx = int(std::lround(box.width * margin)), my = int(std::lround(box.height * margin));
  const cv::Rect crop = cv::Rect(box.x - mx, box.y - my, box.width + 2 * mx, box.height + 2 * my) &
                        cv::Rect(0, 0, input.bgr.cols, input.bgr.rows);
  std::vector<cv::Mat> channels;
  cv::split(input.bgr(crop), channels);
  channels.push_back(input.mask(crop) > 0);
  cv::Mat bgra;
  cv::merge(channels, bgra);
  std::vector<uchar> png;
  if (!cv::imencode(".png", bgra, png)) throw Error(fmt::format("object {} crop: PNG encoding failed", input.object_id));
  return std::string(png.begin(), png.end());
}

}  // namespace spatialpin
