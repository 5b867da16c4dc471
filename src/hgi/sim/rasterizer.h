#pragma once
// A software rasteriser for textured triangles: near-plane clipping, back-face culling,
// front-to-back order with a z-buffer (nearer surfaces skip the texture work of the ones
// behind them), perspective-correct trilinear mip-mapped sampling so that features stay put
// from frame to frame, distance haze and a sky gradient. Pixel (i, j) is sampled at the
// continuous coordinate (i, j), as PinholeCamera::project places pixel centres.

#include <vector>

#include <opencv2/core.hpp>

#include "hgi/geometry/camera.h"
#include "hgi/geometry/se3.h"
#include "hgi/sim/scene.h"
#include "hgi/sim/texture_bank.h"

namespace hgi::sim {

class World;

struct RasterSettings {
  double near_plane = 0.1;         ///< metres in front of the camera
  double far_distance = 200.0;     ///< nothing farther is drawn (haze has hidden it), metres
  float lod_bias = 0.f;            ///< added to the mip level; > 0 is blurrier
  double fog_distance = 90.0;      ///< haze weight is 1 - exp(-depth / fog_distance), metres
  double haze_gray = 178.0;        ///< the haze and the sky at the horizon, gray levels
  double sky_zenith_gray = 222.0;  ///< sky straight up, gray levels
};

/// Triangles gathered for one frame, in camera coordinates.
struct CameraTriangle {
  std::array<Eigen::Vector3f, 3> p;
  std::array<Eigen::Vector2f, 3> uv;  ///< texels of level 0
  const MipTexture* texture = nullptr;
  float shade = 1.f;
  float key = 0.f;  ///< solids: nearest depth (front-to-back order); ground: paint order
};

class Rasterizer {
 public:
  Rasterizer(const geometry::PinholeCamera& camera, const RasterSettings& settings);

  /// Draws the world near the camera plus `extra` triangles (vehicles) seen from T_wc.
  /// Returns CV_32F gray levels, about [0, 255].
  const cv::Mat& render(const World& world, const std::vector<Triangle>& extra,
                        const geometry::SE3& T_wc);

  /// Draws only `triangles` (textures from `bank`): scenes without a World, as in tests.
  const cv::Mat& renderTriangles(const TextureBank& bank, const std::vector<Triangle>& triangles,
                                 const geometry::SE3& T_wc);

  const cv::Mat& depth() const { return inverse_depth_; }  ///< 1/z, 0 where sky
  const geometry::PinholeCamera& camera() const { return camera_; }

 private:
  void gather(const Triangle& t, int id, const TextureBank& bank, const Eigen::Matrix3f& R,
              const Eigen::Vector3f& tr);
  void drawClipped(const CameraTriangle& t, bool depth_test);
  void drawTriangle(const CameraTriangle& t, bool depth_test);
  void drawGathered(const geometry::SE3& T_wc);
  void finish(const Eigen::Matrix3d& R_wc);

  geometry::PinholeCamera camera_;
  RasterSettings settings_;
  cv::Mat color_;
  cv::Mat inverse_depth_;
  std::vector<CameraTriangle> ground_;  ///< painted in order, no depth test
  std::vector<CameraTriangle> solid_;   ///< front to back, depth-tested
  float own_road_y_ = 0.f;      ///< height of the road under the camera (y down)
  float level_tolerance_ = 0.f;  ///< stacked ground farther than this from it: another level
};

}  // namespace hgi::sim
