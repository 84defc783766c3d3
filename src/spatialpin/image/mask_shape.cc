#include "spatialpin/image/mask_shape.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace spatialpin {
namespace {

// Nearest-cell resample of a binary crop into kGrid x kGrid bits. Sampling
// cell centres keeps it cheap and exact for the binary silhouettes we compare.
template <typename Fn>
void SampleGrid(const cv::Mat& mask, const cv::Rect& region, Fn&& set_bit) {
  const int g = MaskShape::kGrid;
  for (int gy = 0; gy < g; ++gy) {
    const int y = region.y + static_cast<int>((gy + 0.5) * region.height / g);
    if (y < 0 || y >= mask.rows) continue;
    const uint8_t* row = mask.ptr<uint8_t>(y);
    for (int gx = 0; gx < g; ++gx) {
      const int x = region.x + static_cast<int>((gx + 0.5) * region.width / g);
      if (x >= 0 && x < mask.cols && row[x]) set_bit(gx, gy);
    }
  }
}

}  // namespace

MaskShape DescribeMask(const cv::Mat& mask) {
  MaskShape s;
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0 || cv::countNonZero(mask(box)) < 8) return s;

  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask(box).clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return s;
  const auto& largest = *std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  const cv::Moments mo = cv::moments(largest);
  double hu[7];
  cv::HuMoments(mo, hu);
  s.orientation = 0.5 * std::atan2(2.0 * mo.mu11, mo.mu20 - mo.mu02);
  const double spread = std::hypot(mo.mu20 - mo.mu02, 2.0 * mo.mu11);
  s.anisotropy = mo.mu20 + mo.mu02 > 0 ? spread / (mo.mu20 + mo.mu02) : 0.0;
  for (int i = 0; i < 7; ++i) {
    const double a = std::abs(hu[i]);
    // Same guard as OpenCV's matchShapes: a vanishing moment carries no shape information.
    s.hu_inv[i] = a > 1e-5 ? 1.0 / (std::copysign(1.0, hu[i]) * std::log10(a)) : 0.0;
  }

  int filled = 0;
  SampleGrid(mask, box, [&](int, int) { ++filled; });
  s.area_fill = static_cast<double>(filled) / (MaskShape::kGrid * MaskShape::kGrid);
  s.aspect = static_cast<double>(box.width) / box.height;

  const int side = std::max(box.width, box.height);
  const cv::Rect square(box.x + box.width / 2 - side / 2, box.y + box.height / 2 - side / 2, side, side);
  SampleGrid(mask, square, [&](int gx, int gy) { s.square_bits[gy] |= uint64_t{1} << gx; });
  for (uint64_t row : s.square_bits) s.square_count += std::popcount(row);
  s.valid = s.square_count > 0;
  return s;
}

double HuDistance(const MaskShape& a, const MaskShape& b) {
  double d = 0;
  for (int i = 0; i < 7; ++i)
    if (a.hu_inv[i] != 0 && b.hu_inv[i] != 0) d += std::abs(a.hu_inv[i] - b.hu_inv[i]);
  return d;
}

double SquareIou(const MaskShape& a, const MaskShape& b) {
  int inter = 0;
  for (int i = 0; i < MaskShape::kGrid; ++i) inter += std::popcount(a.square_bits[i] & b.square_bits[i]);
  const int uni = a.square_count + b.square_count - inter;
  return uni > 0 ? static_cast<double>(inter) / uni : 0.0;
}

double TemplateLoss(const MaskShape& observed, const MaskShape& candidate, const TemplateLossWeights& w) {
  const double lo = std::min(observed.area_fill, candidate.area_fill);
  const double hi = std::max(observed.area_fill, candidate.area_fill);
  const double area = hi > 0 ? std::abs(1.0 - lo / hi) : 1.0;
  return w.alpha * area + w.beta * HuDistance(observed, candidate) + w.gamma * (1.0 - SquareIou(observed, candidate));
}

}  // namespace spatialpin
