#include "hgi/slam/match/rotation_histogram.h"

#include <array>
#include <cmath>

namespace hgi::slam {

RotationHistogram::RotationHistogram(int bins, float secondary_peak_ratio)
    : bins_(static_cast<std::size_t>(bins)), secondary_peak_ratio_(secondary_peak_ratio) {}

void RotationHistogram::add(std::size_t match_id, float angle1, float angle2) {
  float rotation = angle1 - angle2;
  if (rotation < 0) rotation += 360.0f;
  const auto n = static_cast<int>(bins_.size());
  int bin = static_cast<int>(std::floor(rotation * static_cast<float>(n) / 360.0f));
  if (bin >= n || bin < 0) bin = 0;
  bins_[static_cast<std::size_t>(bin)].push_back(match_id);
}

std::vector<std::size_t> RotationHistogram::inconsistentMatches() const {
  // The three largest bins; the second and third only if they are not negligible.
  std::array<int, 3> top{-1, -1, -1};
  std::array<std::size_t, 3> counts{0, 0, 0};
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    const std::size_t c = bins_[b].size();
    if (c > counts[0]) {
      counts = {c, counts[0], counts[1]};
      top = {static_cast<int>(b), top[0], top[1]};
    } else if (c > counts[1]) {
      counts = {counts[0], c, counts[1]};
      top = {top[0], static_cast<int>(b), top[1]};
    } else if (c > counts[2]) {
      counts[2] = c;
      top[2] = static_cast<int>(b);
    }
  }
  const float min_count = secondary_peak_ratio_ * static_cast<float>(counts[0]);
  if (static_cast<float>(counts[1]) < min_count)
    top[1] = top[2] = -1;
  else if (static_cast<float>(counts[2]) < min_count)
    top[2] = -1;
  std::vector<std::size_t> out;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    const int bi = static_cast<int>(b);
    if (bi == top[0] || bi == top[1] || bi == top[2]) continue;
    out.insert(out.end(), bins_[b].begin(), bins_[b].end());
  }
  return out;
}

int ClearInconsistentMatches(const RotationHistogram& histogram,
                             std::vector<std::shared_ptr<MapPoint>>& map_points) {
  int cleared = 0;
  for (std::size_t b : histogram.inconsistentMatches()) {
    map_points[b].reset();
    ++cleared;
  }
  return cleared;
}

}  // namespace hgi::slam
