#pragma once

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

namespace spatialpin {

// What the template loss compares of one binary silhouette (appendix, "Object
// 6D Pose Estimation"): the log-Hu moments of its largest contour and the
// area of its bounding-box crop resized to a fixed size; plus, beyond the
// paper, an aspect-preserving crop as bits for an IoU term (Hu moments and the
// stretched crop are blind to the box's aspect ratio and in-plane angle).
struct MaskShape {
  static constexpr int kGrid = 64;  // crop side in cells for the area and IoU terms
  bool valid = false;
  std::array<double, 7> hu_inv{};   // 1 / (sgn(h) * log10|h|), 0 where |h| is negligible
  double area_fill = 0;             // sum(resize(crop(M))) / kGrid^2: fill of the bounding box
  double aspect = 1;                // bbox width / height
  // Orientation of the silhouette's major axis in the image (x right, y down),
  // radians in (-pi/2, pi/2], and how elongated it is (0 = isotropic, 1 = a line).
  double orientation = 0;
  double anisotropy = 0;
  std::array<uint64_t, kGrid> square_bits{};  // square crop around the bbox centre, resized to kGrid^2
  int square_count = 0;
};

// Describes the nonzero pixels of `mask` (CV_8U). Invalid when the mask has
// fewer than a handful of pixels.
MaskShape DescribeMask(const cv::Mat& mask);

// Defaults chosen by measurement (48 box poses, on and off axis, a hypothesis
// within 15 degrees of the truth): the paper's two terms alone 33%, all three
// at weight 1 73%, these weights 96%. At template resolutions the Hu moments
// of small silhouettes are noisy, so the IoU term carries the decision and
// the paper's terms break near-ties.
struct TemplateLossWeights {
  double alpha = 0.2;   // the paper's area term
  double beta = 0.05;   // the paper's Hu-moment term
  double gamma = 1.0;   // square-crop IoU term (ours)
};

// alpha |1 - min(paA, paB) / max(paA, paB)| + beta sum_h |huA_h - huB_h| + gamma (1 - IoU).
double TemplateLoss(const MaskShape& observed, const MaskShape& candidate, const TemplateLossWeights& w);
// The paper's Hu term alone (rotation invariant): sum_h |huA_h - huB_h|.
double HuDistance(const MaskShape& a, const MaskShape& b);
double SquareIou(const MaskShape& a, const MaskShape& b);

}  // namespace spatialpin
