#pragma once

// Internal to render/: the coverage rule shared by Render and RenderMask, so
// both draw exactly the same pixels.

#include <algorithm>
#include <cmath>
#include <cstdint>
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

inline int32_t SnapToSubpixel(float px) { return static_cast<int32_t>(std::lrint(px * float(kSubpixelOne))); }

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

// Calls fn(x, y, wa, wb, wc) for every pixel whose centre the triangle covers,
// inside [0, width) x [0, height). wa, wb, wc >= 0 are the unnormalised
// barycentric weights of a, b and c (edge function values, summing to the
// absolute doubled area). Either winding is drawn; degenerate triangles draw
// nothing.
template <class PixelFn>
inline void RasterizeTriangle(ScreenVertex a, ScreenVertex b, ScreenVertex c, int width, int height,
                              PixelFn&& fn) {
  const int64_t area = (int64_t{b.x} - a.x) * (int64_t{c.y} - a.y) - (int64_t{b.y} - a.y) * (int64_t{c.x} - a.x);
  if (area == 0) return;
  // Pixel centres k * 256 inside the bounds: ceil(min / 256) .. floor(max / 256).
  const int32_t min_x = std::min({a.x, b.x, c.x}), max_x = std::max({a.x, b.x, c.x});
  const int32_t min_y = std::min({a.y, b.y, c.y}), max_y = std::max({a.y, b.y, c.y});
  const int x0 = std::max<int>(0, (min_x + int32_t(kSubpixelOne - 1)) >> kSubpixelBits);
  const int x1 = std::min<int>(width - 1, max_x >> kSubpixelBits);
  const int y0 = std::max<int>(0, (min_y + int32_t(kSubpixelOne - 1)) >> kSubpixelBits);
  const int y1 = std::min<int>(height - 1, max_y >> kSubpixelBits);
  if (x0 > x1 || y0 > y1) return;

  const bool flip = area < 0;
  const Edge ea = MakeEdge(b, c, flip), eb = MakeEdge(c, a, flip), ec = MakeEdge(a, b, flip);
  const int64_t px = int64_t{x0} << kSubpixelBits, py = int64_t{y0} << kSubpixelBits;
  int64_t row_a = ea.a * px + ea.b * py + ea.c - ea.bias;
  int64_t row_b = eb.a * px + eb.b * py + eb.c - eb.bias;
  int64_t row_c = ec.a * px + ec.b * py + ec.c - ec.bias;
  const int64_t step_xa = ea.a << kSubpixelBits, step_xb = eb.a << kSubpixelBits, step_xc = ec.a << kSubpixelBits;
  const int64_t step_ya = ea.b << kSubpixelBits, step_yb = eb.b << kSubpixelBits, step_yc = ec.b << kSubpixelBits;
  for (int y = y0; y <= y1; ++y) {
    int64_t wa = row_a, wb = row_b, wc = row_c;
    for (int x = x0; x <= x1; ++x) {
      if ((wa | wb | wc) >= 0) fn(x, y, wa + ea.bias, wb + eb.bias, wc + ec.bias);
      wa += step_xa;
      wb += step_xb;
      wc += step_xc;
    }
    row_a += step_ya;
    row_b += step_yb;
    row_c += step_yc;
  }
}

}  // namespace spatialpin::raster
