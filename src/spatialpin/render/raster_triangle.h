#pragma once

// Internal to render/: the coverage rule shared by Render and RenderMask, so
// both draw exactly the same pixels.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>

namespace spatialpin::raster {

// Vertices are snapped to 1/256 pixel so that the coverage test is exact
// integer arithmetic: a pixel centre on a shared edge belongs to exactly one
// of the two triangles.
inline constexpr int kSubpixelBits = 8;
inline constexpr int64_t kSubpixelOne = int64_t{1} << kSubpixelBits;
// Projected vertices farther than this from the image origin are clipped in
// 3D first (guard band), bounding snapped coordinates by 2^22 and edge
// function values by 2^46.
inline constexpr float kGuardBandPx = 16384.0f;

struct ScreenVertex {
  int32_t x = 0, y = 0;  // pixel coordinates in 1/256 px
};

// Round half up, without libm (std::lrint is a call on baseline x86-64). |px|
// is within the guard band, so the double is exact.
inline int32_t SnapToSubpixel(float px) {
  const double s = double(px) * double(kSubpixelOne) + 0.5;
  const int32_t truncated = static_cast<int32_t>(s);
  return truncated - (s < truncated);  // floor
}

// One edge's function E(X, Y) = a X + b Y + c over snapped coordinates,
// positive inside. A pixel centre is covered when E - bias >= 0: bias is 1 on
// edges that must not own the centres lying exactly on them, else 0.
struct Edge {
  int64_t a, b, c, bias;
};

// Edge p -> q. `flip` reverses it, for triangles wound the other way on screen.
inline Edge MakeEdge(ScreenVertex p, ScreenVertex q, bool flip) {
  int64_t dx = int64_t{q.x} - p.x, dy = int64_t{q.y} - p.y;
  if (flip) dx = -dx, dy = -dy;
  // With y down and the interior on the positive side, a top edge runs
  // horizontally to the right and a left edge runs upwards.
  const bool top_left = dy < 0 || (dy == 0 && dx > 0);
  return {-dy, dx, dy * p.x - dx * p.y, top_left ? 0 : 1};
}

// Twice the signed screen area; negative for a face wound counter-clockwise
// seen from the camera (y points down), i.e. a front face of an outward mesh.
inline int64_t DoubledArea(ScreenVertex a, ScreenVertex b, ScreenVertex c) {
  return (int64_t{b.x} - a.x) * (int64_t{c.y} - a.y) - (int64_t{b.y} - a.y) * (int64_t{c.x} - a.x);
}

// A triangle ready to scan: the pixel-centre bounds it may cover inside the
// image, and its three edges (opposite a, b, c) oriented so that the interior
// is positive whichever way the triangle is wound on screen.
struct TriangleSetup {
  int x0, x1, y0, y1;
  Edge ea, eb, ec;
};

// False when the triangle is degenerate or covers no pixel centre's bounds.
inline bool SetupTriangle(ScreenVertex a, ScreenVertex b, ScreenVertex c, int width, int height,
                          TriangleSetup& t) {
  const int64_t area = DoubledArea(a, b, c);
  if (area == 0) return false;
  // Pixel centres k * 256 inside the bounds: ceil(min / 256) .. floor(max / 256).
  constexpr int32_t kRoundUp = int32_t(kSubpixelOne - 1);
  t.x0 = std::max<int>(0, (std::min({a.x, b.x, c.x}) + kRoundUp) >> kSubpixelBits);
  t.x1 = std::min<int>(width - 1, std::max({a.x, b.x, c.x}) >> kSubpixelBits);
  t.y0 = std::max<int>(0, (std::min({a.y, b.y, c.y}) + kRoundUp) >> kSubpixelBits);
  t.y1 = std::min<int>(height - 1, std::max({a.y, b.y, c.y}) >> kSubpixelBits);
  if (t.x0 > t.x1 || t.y0 > t.y1) return false;
  const bool flip = area < 0;
  t.ea = MakeEdge(b, c, flip);
  t.eb = MakeEdge(c, a, flip);
  t.ec = MakeEdge(a, b, flip);
  return true;
}

// Biased edge value at pixel centre (x, y): covered when >= 0.
inline int64_t EdgeAt(const Edge& e, int x, int y) {
  return e.a * (int64_t{x} << kSubpixelBits) + e.b * (int64_t{y} << kSubpixelBits) + e.c - e.bias;
}

// Calls fn(x, y, wa, wb, wc) for every pixel whose centre the triangle covers,
// inside [0, width) x [0, height). wa, wb, wc >= 0 are the unnormalised
// barycentric weights of a, b and c (edge function values, summing to the
// absolute doubled area). Either winding is drawn; degenerate triangles draw
// nothing.
template <class PixelFn>
inline void RasterizeTriangle(ScreenVertex a, ScreenVertex b, ScreenVertex c, int width, int height,
                              PixelFn&& fn) {
  TriangleSetup t;
  if (!SetupTriangle(a, b, c, width, height, t)) return;
  int64_t row_a = EdgeAt(t.ea, t.x0, t.y0), row_b = EdgeAt(t.eb, t.x0, t.y0), row_c = EdgeAt(t.ec, t.x0, t.y0);
  const int64_t step_xa = t.ea.a << kSubpixelBits, step_xb = t.eb.a << kSubpixelBits,
                step_xc = t.ec.a << kSubpixelBits;
  const int64_t step_ya = t.ea.b << kSubpixelBits, step_yb = t.eb.b << kSubpixelBits,
                step_yc = t.ec.b << kSubpixelBits;
  for (int y = t.y0; y <= t.y1; ++y) {
    int64_t wa = row_a, wb = row_b, wc = row_c;
    for (int x = t.x0; x <= t.x1; ++x) {
      if ((wa | wb | wc) >= 0) fn(x, y, wa + t.ea.bias, wb + t.eb.bias, wc + t.ec.bias);
      wa += step_xa;
      wb += step_xb;
      wc += step_xc;
    }
    row_a += step_ya;
    row_b += step_yb;
    row_c += step_yc;
  }
}

// Sets the covered pixels of an 8-bit image (row pointer data, `stride`
// bytes apart) to 255: the same pixels as RasterizeTriangle, without branches
// per pixel, whose outcomes are unpredictable on small triangles.
inline void FillTriangleMask(ScreenVertex a, ScreenVertex b, ScreenVertex c, int width, int height, uint8_t* data,
                             size_t stride) {
  TriangleSetup t;
  if (!SetupTriangle(a, b, c, width, height, t)) return;
  int64_t row_a = EdgeAt(t.ea, t.x0, t.y0), row_b = EdgeAt(t.eb, t.x0, t.y0), row_c = EdgeAt(t.ec, t.x0, t.y0);
  const int64_t step_xa = t.ea.a << kSubpixelBits, step_xb = t.eb.a << kSubpixelBits,
                step_xc = t.ec.a << kSubpixelBits;
  const int64_t step_ya = t.ea.b << kSubpixelBits, step_yb = t.eb.b << kSubpixelBits,
                step_yc = t.ec.b << kSubpixelBits;
  const int n = t.x1 - t.x0 + 1;
  uint8_t* row = data + t.y0 * stride + t.x0;
  for (int y = t.y0; y <= t.y1; ++y, row += stride) {
    int64_t wa = row_a, wb = row_b, wc = row_c;
    for (int i = 0; i < n; ++i) {
      // All three non-negative <=> sign bit of the OR clear.
      row[i] |= static_cast<uint8_t>(~((wa | wb | wc) >> 63));
      wa += step_xa;
      wb += step_xb;
      wc += step_xc;
    }
    row_a += step_ya;
    row_b += step_yb;
    row_c += step_yc;
  }
}

// Rows of a padded mask: FillTriangleMaskPadded may write up to 3 pixels
// beyond the image on the right and 3 rows below it (never covered ones
// inside the image, but the bytes must exist).
inline constexpr int kMaskPadding = 3;

namespace detail {
typedef int32_t V4i __attribute__((vector_size(16)));
typedef int8_t V16b __attribute__((vector_size(16)));

// Four pixels of a row: covered lanes OR 0xFF into row[0..3]. Lanes are all
// ones or all zeros, so any byte of a lane serves, whatever the endianness.
inline void Or4(uint8_t* row, V4i wa, V4i wb, V4i wc) {
  const V4i covered = (wa | wb | wc) >= 0;
#if defined(__clang__)  // the same byte gather: clang has no __builtin_shuffle (the fuzz build)
  const V16b lanes = reinterpret_cast<V16b>(covered);
  const V16b bytes = __builtin_shufflevector(lanes, lanes, 0, 4, 8, 12, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
#else
  const V16b bytes = __builtin_shuffle(reinterpret_cast<V16b>(covered),
                                       V16b{0, 4, 8, 12, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
#endif
  uint32_t word, old;
  std::memcpy(&word, &bytes, 4);
  std::memcpy(&old, row, 4);
  old |= word;
  std::memcpy(row, &old, 4);
}
}  // namespace detail

// FillTriangleMask for a mask padded by kMaskPadding columns and rows, four
// pixels at a time in 32-bit lanes when the triangle is small enough for
// them (extent under 64 px keeps every edge value below 2^30), and with no
// loop at all for bounds up to 4 x 4 pixels, which most faces of a
// template-sized mesh are: there, loop exits are the branch mispredictions
// that cost the most.
[[gnu::always_inline]] inline void FillTriangleMaskPadded(ScreenVertex a, ScreenVertex b, ScreenVertex c, int width, int height,
                                   uint8_t* data, size_t stride) {
  using detail::V4i;
  const int32_t extent_x = std::max({a.x, b.x, c.x}) - std::min({a.x, b.x, c.x});
  const int32_t extent_y = std::max({a.y, b.y, c.y}) - std::min({a.y, b.y, c.y});
  constexpr int32_t kSmall = 64 << kSubpixelBits;
  if (extent_x >= kSmall || extent_y >= kSmall) {
    FillTriangleMask(a, b, c, width, height, data, stride);
    return;
  }
  TriangleSetup t;
  if (!SetupTriangle(a, b, c, width, height, t)) return;
  const int32_t sxa = int32_t(t.ea.a) << kSubpixelBits, sxb = int32_t(t.eb.a) << kSubpixelBits,
                sxc = int32_t(t.ec.a) << kSubpixelBits;
  const int32_t sya = int32_t(t.ea.b) << kSubpixelBits, syb = int32_t(t.eb.b) << kSubpixelBits,
                syc = int32_t(t.ec.b) << kSubpixelBits;
  const V4i lanes{0, 1, 2, 3};
  V4i ra = int32_t(EdgeAt(t.ea, t.x0, t.y0)) + lanes * sxa;
  V4i rb = int32_t(EdgeAt(t.eb, t.x0, t.y0)) + lanes * sxb;
  V4i rc = int32_t(EdgeAt(t.ec, t.x0, t.y0)) + lanes * sxc;
  uint8_t* row = data + t.y0 * stride + t.x0;
  if (t.x1 - t.x0 < 4 && t.y1 - t.y0 < 4) {
    // Pixels past the bounds fail an edge test unless they lie past the
    // image border, in the padding.
    detail::Or4(row, ra, rb, rc);
    detail::Or4(row + stride, ra + sya, rb + syb, rc + syc);
    detail::Or4(row + 2 * stride, ra + 2 * sya, rb + 2 * syb, rc + 2 * syc);
    detail::Or4(row + 3 * stride, ra + 3 * sya, rb + 3 * syb, rc + 3 * syc);
    return;
  }
  const int chunks = (t.x1 - t.x0) / 4 + 1;
  for (int y = t.y0; y <= t.y1; ++y, row += stride) {
    V4i wa = ra, wb = rb, wc = rc;
    for (int k = 0; k < chunks; ++k) {
      detail::Or4(row + 4 * k, wa, wb, wc);
      wa += 4 * sxa;
      wb += 4 * sxb;
      wc += 4 * sxc;
    }
    ra += sya;
    rb += syb;
    rc += syc;
  }
}

}  // namespace spatialpin::raster
