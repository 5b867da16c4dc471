#pragma once
// Mip-mapped 8-bit gray textures with power-of-two sizes, sampled with wrap-around addressing
// and trilinear filtering so that distant surfaces neither alias nor shimmer from frame to
// frame (aliasing would give keypoints that do not survive to the next frame).

#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace hgi::sim {

class MipTexture {
 public:
  /// level0 must be CV_8UC1 with power-of-two width and height.
  explicit MipTexture(const cv::Mat& level0);

  int width() const { return levels_.front().cols; }
  int height() const { return levels_.front().rows; }
  int levelCount() const { return static_cast<int>(levels_.size()); }
  const cv::Mat& level(int i) const { return levels_[static_cast<std::size_t>(i)]; }

  /// Texel coordinates (u, v) of level 0, texel centres at +0.5; `lod` is log2 of the texels
  /// a pixel covers. Returns intensity in [0, 255].
  float sample(float u, float v, float lod) const {
    if (lod <= 0.f) return bilinear(0, u, v);
    const float max_level = static_cast<float>(levels_.size() - 1);
    if (lod >= max_level) return bilinear(static_cast<int>(max_level), u, v);
    const int lo = static_cast<int>(lod);
    const float t = lod - static_cast<float>(lo);
    return (1.f - t) * bilinear(lo, u, v) + t * bilinear(lo + 1, u, v);
  }

 private:
  float bilinear(int lvl, float u, float v) const {
    const cv::Mat& m = levels_[static_cast<std::size_t>(lvl)];
    const float scale = 1.f / static_cast<float>(1 << lvl);
    const float x = u * scale - 0.5f;
    const float y = v * scale - 0.5f;
    const float fx0 = std::floor(x);
    const float fy0 = std::floor(y);
    const float ax = x - fx0;
    const float ay = y - fy0;
    const int wm = m.cols - 1;
    const int hm = m.rows - 1;
    const int x0 = static_cast<int>(fx0) & wm;
    const int y0 = static_cast<int>(fy0) & hm;
    const int x1 = (x0 + 1) & wm;
    const int y1 = (y0 + 1) & hm;
    const std::uint8_t* r0 = m.ptr<std::uint8_t>(y0);
    const std::uint8_t* r1 = m.ptr<std::uint8_t>(y1);
    const float top = r0[x0] + ax * (static_cast<float>(r0[x1]) - r0[x0]);
    const float bottom = r1[x0] + ax * (static_cast<float>(r1[x1]) - r1[x0]);
    return top + ay * (bottom - top);
  }

  std::vector<cv::Mat> levels_;
};

/// All textures of a world, addressed by index.
class TextureBank {
 public:
  int add(const cv::Mat& level0);
  const MipTexture& operator[](int id) const { return textures_[static_cast<std::size_t>(id)]; }
  int size() const { return static_cast<int>(textures_.size()); }
  /// Reserves `count` slots filled later by set() (parallel generation, fixed ids).
  int reserve(int count);
  void set(int id, const cv::Mat& level0);
  std::size_t bytes() const;

 private:
  std::vector<MipTexture> textures_;
};

/// Smallest power of two >= value, clamped to [lo, hi].
int PowerOfTwoAtLeast(double value, int lo, int hi);

}  // namespace hgi::sim
