#include "hgi/slam/data/camera_geometry.h"

#include <algorithm>
#include <cmath>

namespace hgi::slam {

std::shared_ptr<const CameraGeometry> CameraGeometry::Create(
    const geometry::PinholeCamera& camera, const feature::OrbExtractor& extractor) {
  auto g = std::make_shared<CameraGeometry>();
  g->calibrated = camera;
  g->pinhole = camera.undistorted();
  g->fx = static_cast<float>(camera.fx);
  g->fy = static_cast<float>(camera.fy);
  g->cx = static_cast<float>(camera.cx);
  g->cy = static_cast<float>(camera.cy);
  g->inv_fx = 1.0f / g->fx;
  g->inv_fy = 1.0f / g->fy;

  // Bounds of the undistorted image: the undistorted corners (as ORB-SLAM's ComputeImageBounds).
  const auto w = static_cast<float>(camera.width), h = static_cast<float>(camera.height);
  const auto corners = camera.undistortPoints({{0, 0}, {w, 0}, {0, h}, {w, h}});
  g->min_x = std::min(corners[0].x, corners[2].x);
  g->max_x = std::max(corners[1].x, corners[3].x);
  g->min_y = std::min(corners[0].y, corners[1].y);
  g->max_y = std::max(corners[2].y, corners[3].y);
  g->grid_cells_per_pixel_x = static_cast<float>(kGridCols) / (g->max_x - g->min_x);
  g->grid_cells_per_pixel_y = static_cast<float>(kGridRows) / (g->max_y - g->min_y);

  g->num_levels = extractor.settings().num_levels;
  g->scale_factor = static_cast<float>(extractor.settings().scale_factor);
  g->log_scale_factor = std::log(g->scale_factor);
  for (int i = 0; i < g->num_levels; ++i) {
    const auto s = static_cast<float>(extractor.scaleFactors()[static_cast<std::size_t>(i)]);
    g->scale_factors.push_back(s);
    g->inv_scale_factors.push_back(1.0f / s);
    g->level_sigma2.push_back(s * s);
    g->inv_level_sigma2.push_back(1.0f / (s * s));
  }
  return g;
}

bool CameraGeometry::cellOf(float u, float v, int* col, int* row) const {
  const auto c = static_cast<int>(std::floor((u - min_x) * grid_cells_per_pixel_x));
  const auto r = static_cast<int>(std::floor((v - min_y) * grid_cells_per_pixel_y));
  if (c < 0 || c >= kGridCols || r < 0 || r >= kGridRows) return false;
  *col = c;
  *row = r;
  return true;
}

int CameraGeometry::predictLevel(float distance, float max_distance) const {
  const float ratio = max_distance / distance;
  const int level = static_cast<int>(std::ceil(std::log(ratio) / log_scale_factor));
  return std::clamp(level, 0, num_levels - 1);
}

}  // namespace hgi::slam
