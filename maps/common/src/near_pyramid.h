#pragma once
// The least near edge of the surface band (depth - band) over rectangles of a depth image, from a
// min pyramid built once per frame: what conservative free space (OccupancyConfig::
// conservative_free_space) tests a voxel's whole image footprint against.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace mavex::maps {

class NearPyramid {
 public:
  /// Level 0 per pixel: depth - band where valid; an invalid pixel +inf where it clears space
  /// (clear_invalid), else -inf (it tells nothing: nothing behind it is free). Each level above
  /// holds the least of 2 x 2 cells below.
  void Build(const std::vector<float>& depth_m, const std::vector<float>& band_m, int width, int height,
             bool clear_invalid) {
    levels_.clear();
    sizes_.clear();
    std::vector<float> base(depth_m.size());
    for (std::size_t i = 0; i < depth_m.size(); ++i) {
      const float d = depth_m[i];
      base[i] = std::isfinite(d) && d > 0.0f ? d - band_m[i]
                                             : (clear_invalid ? std::numeric_limits<float>::infinity()
                                                              : -std::numeric_limits<float>::infinity());
    }
    levels_.push_back(std::move(base));
    sizes_.push_back({width, height});
    while (sizes_.back()[0] > 1 || sizes_.back()[1] > 1) {
      const int w = sizes_.back()[0], h = sizes_.back()[1];
      const int w2 = (w + 1) / 2, h2 = (h + 1) / 2;
      const std::vector<float>& below = levels_.back();
      std::vector<float> up(static_cast<std::size_t>(w2) * h2);
      for (int y = 0; y < h2; ++y) {
        for (int x = 0; x < w2; ++x) {
          float m = std::numeric_limits<float>::infinity();
          for (int dy = 0; dy < 2 && 2 * y + dy < h; ++dy) {
            for (int dx = 0; dx < 2 && 2 * x + dx < w; ++dx)
              m = std::min(m, below[static_cast<std::size_t>(2 * y + dy) * w + 2 * x + dx]);
          }
          up[static_cast<std::size_t>(y) * w2 + x] = m;
        }
      }
      levels_.push_back(std::move(up));
      sizes_.push_back({w2, h2});
    }
  }

  /// The least value over the pixels [u0, u1] x [v0, v1] (clamped to the image), or over the few
  /// more that the cells of one level holding them cover: never more than the true least.
  float Min(int u0, int v0, int u1, int v1) const {
    const int w = sizes_[0][0], h = sizes_[0][1];
    u0 = std::clamp(u0, 0, w - 1), u1 = std::clamp(u1, 0, w - 1), v0 = std::clamp(v0, 0, h - 1),
    v1 = std::clamp(v1, 0, h - 1);
    const int extent = std::max(u1 - u0, v1 - v0) + 1;
    int level = 0;
    while ((1 << level) < extent && level + 1 < static_cast<int>(levels_.size())) ++level;
    const int lw = sizes_[level][0];
    float m = std::numeric_limits<float>::infinity();
    for (int y = v0 >> level; y <= v1 >> level; ++y) {
      for (int x = u0 >> level; x <= u1 >> level; ++x)
        m = std::min(m, levels_[level][static_cast<std::size_t>(y) * lw + x]);
    }
    return m;
  }

 private:
  std::vector<std::vector<float>> levels_;
  std::vector<std::array<int, 2>> sizes_;
};

}  // namespace mavex::maps
