#include "hgi/slam/data/feature_grid.h"

#include <algorithm>
#include <cmath>

namespace hgi::slam {

FeatureGrid::FeatureGrid(const std::vector<cv::KeyPoint>& keypoints, const CameraGeometry& camera) {
  constexpr int kCells = kGridCols * kGridRows;
  std::vector<int> cell_of(keypoints.size(), -1);
  std::vector<std::uint32_t> counts(kCells, 0);
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    int col = 0, row = 0;
    if (!camera.cellOf(keypoints[i].pt.x, keypoints[i].pt.y, &col, &row)) continue;
    cell_of[i] = row * kGridCols + col;
    ++counts[static_cast<std::size_t>(cell_of[i])];
  }
  // Counting sort by cell.
  offsets_.assign(kCells + 1, 0);
  for (int c = 0; c < kCells; ++c)
    offsets_[c + 1] = offsets_[c] + counts[static_cast<std::size_t>(c)];
  indices_.resize(offsets_.back());
  std::vector<std::uint32_t> next(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t i = 0; i < keypoints.size(); ++i)
    if (cell_of[i] >= 0)
      indices_[next[static_cast<std::size_t>(cell_of[i])]++] = static_cast<std::uint32_t>(i);
}

std::vector<std::size_t> FeatureGrid::featuresInArea(const std::vector<cv::KeyPoint>& keypoints,
                                                     float x, float y, float radius,
                                                     const CameraGeometry& camera, int min_level,
                                                     int max_level) const {
  std::vector<std::size_t> out;
  featuresInArea(keypoints, x, y, radius, camera, min_level, max_level, &out);
  return out;
}

void FeatureGrid::featuresInArea(const std::vector<cv::KeyPoint>& keypoints, float x, float y,
                                 float radius, const CameraGeometry& camera, int min_level,
                                 int max_level, std::vector<std::size_t>* out) const {
  out->clear();
  if (offsets_.empty()) return;
  const int min_col = std::max(
      0, static_cast<int>(std::floor((x - radius - camera.min_x) * camera.grid_cells_per_pixel_x)));
  const int max_col = std::min(
      kGridCols - 1,
      static_cast<int>(std::floor((x + radius - camera.min_x) * camera.grid_cells_per_pixel_x)));
  const int min_row = std::max(
      0, static_cast<int>(std::floor((y - radius - camera.min_y) * camera.grid_cells_per_pixel_y)));
  const int max_row = std::min(
      kGridRows - 1,
      static_cast<int>(std::floor((y + radius - camera.min_y) * camera.grid_cells_per_pixel_y)));
  if (min_col > max_col || min_row > max_row) return;
  for (int row = min_row; row <= max_row; ++row) {
    for (int col = min_col; col <= max_col; ++col) {
      const auto cell = static_cast<std::size_t>(row * kGridCols + col);
      for (std::uint32_t k = offsets_[cell]; k < offsets_[cell + 1]; ++k) {
        const cv::KeyPoint& kp = keypoints[indices_[k]];
        if (min_level >= 0 && kp.octave < min_level) continue;
        if (max_level >= 0 && kp.octave > max_level) continue;
        if (std::fabs(kp.pt.x - x) < radius && std::fabs(kp.pt.y - y) < radius)
          out->push_back(indices_[k]);
      }
    }
  }
}

}  // namespace hgi::slam
