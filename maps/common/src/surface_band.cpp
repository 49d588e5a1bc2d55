#include "surface_band.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mavex/core/parallel.h"

namespace mavex::maps {

namespace {

// The bands of rows [v_begin, v_end) (within 1 .. h - 2), written into `band`. Compiled twice,
// for AVX2 (8 pixels a step) and for any x86-64 (SSE2, 4), the faster taken at load: the same
// bands bit for bit, as every operation here (+ - * /, sqrt, min, max, compares) is exact per
// lane and AVX2 brings no fused multiply-add.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default")))
#endif
void BandRows(const DepthFrame& frame, float sigma, float normal_sigma, int v_begin, int v_end, float* band) {
  const CameraIntrinsics& k = frame.intrinsics;
  const int w = k.width_px;
  const float max_secant = static_cast<float>(1.0 / std::cos(kMaxBandIncidenceDeg * M_PI / 180.0));
  const float fx = static_cast<float>(k.fx_px), fy = static_cast<float>(k.fy_px);
  const float inverse_fx = 1.0f / fx, x0 = (0.5f - static_cast<float>(k.cx_px)) / fx;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  // A plane n . p = c seen through rays p = d (x, y, 1) has 1/d = (n / c) . (x, y, 1): the
  // gradient of the inverse depth over (x, y) gives q = n / c = (g_x, g_y, 1/d - g_x x - g_y y).
  // A point delta off the plane along n is delta / |n . m| off it along z, which is delta d |q|
  // (d |q| |m| = 1 / cos(incidence)). Branch-free so that the loop vectorises; invalid depths
  // (NaN, inf, <= 0) fail `valid` and give an infinite step.
  auto valid = [](float d) { return (d > 0.0f) & (d < kInf); };
  for (int v = v_begin; v < v_end; ++v) {
    const float* __restrict up = frame.depth_m.data() + static_cast<std::size_t>(v - 1) * w;
    const float* __restrict mid = up + w;
    const float* __restrict down = mid + w;
    float* __restrict out = band + static_cast<std::size_t>(v) * w;
    const float y = static_cast<float>((v + 0.5 - k.cy_px) / k.fy_px);
    for (int u = 1; u + 1 < w; ++u) {
      const float d = mid[u], l = mid[u - 1], r = mid[u + 1], a = up[u], b = down[u];
      // On each axis the neighbour whose depth is closer (a depth edge is not a slanted surface).
      const float step_l = valid(l) ? std::abs(l - d) : kInf, step_r = valid(r) ? std::abs(r - d) : kInf;
      const float step_a = valid(a) ? std::abs(a - d) : kInf, step_b = valid(b) ? std::abs(b - d) : kInf;
      const bool right = step_r < step_l, below = step_b < step_a;
      const float nu = right ? r : l, nv = below ? b : a;
      const float step_u = std::min(step_l, step_r), step_v = std::min(step_a, step_b);
      // Change of 1/d towards +u and +v, per unit of x and y.
      const float gx = (right ? fx : -fx) * (d - nu) / (nu * d);
      const float gy = (below ? fy : -fy) * (d - nv) / (nv * d);
      const float x = x0 + static_cast<float>(u) * inverse_fx;
      const float gz = 1.0f / d - gx * x - gy * y;
      const float z_per_normal = std::min(d * std::sqrt(gx * gx + gy * gy + gz * gz), max_secant);
      // A voxel centre projects anywhere in the pixel, where the surface's depth differs from
      // the pixel centre's by up to half a step on each axis.
      const float slope = 0.5f * std::min(step_u + step_v, d);
      const bool estimated = valid(d) & (step_u < kInf) & (step_v < kInf);
      out[u] = estimated ? std::max(sigma, normal_sigma * z_per_normal + slope) : sigma;
    }
  }
}

}  // namespace

void SurfaceBands(const DepthFrame& frame, double sigma_m, double normal_sigma_m, std::vector<float>& band,
                  int threads) {
  const int w = frame.intrinsics.width_px, h = frame.intrinsics.height_px;
  const float sigma = static_cast<float>(sigma_m);
  band.assign(static_cast<std::size_t>(w) * h, sigma);
  if (normal_sigma_m <= 0.0 || w < 3 || h < 3) return;
  const float normal_sigma = static_cast<float>(normal_sigma_m);
  // Rows 1 .. h - 2, in `threads` bands.
  ForBands(h - 2, threads,
           [&](int begin, int end) { BandRows(frame, sigma, normal_sigma, 1 + begin, 1 + end, band.data()); });
}

}  // namespace mavex::maps
