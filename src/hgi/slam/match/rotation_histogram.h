#pragma once
// Orientation consistency check of a set of matches: the keypoint angle differences of
// correct matches cluster around the camera roll, so only the three most populated bins of
// their histogram are kept (ORB-SLAM's ComputeThreeMaxima).

#include <cstddef>
#include <memory>
#include <vector>

namespace hgi::slam {

class RotationHistogram {
 public:
  /// `bins` over 360 degrees (ORB-SLAM2's HISTO_LENGTH = 30); secondary peaks smaller than
  /// `secondary_peak_ratio` of the largest one are not kept (ORB-SLAM2: 0.1).
  explicit RotationHistogram(int bins = 30, float secondary_peak_ratio = 0.1f);

  /// Records match `match_id` with keypoint angles (degrees) in the two images.
  void add(std::size_t match_id, float angle1, float angle2);
  /// Matches outside the three largest bins.
  std::vector<std::size_t> inconsistentMatches() const;

 private:
  std::vector<std::vector<std::size_t>> bins_;
  float secondary_peak_ratio_;
};

class MapPoint;

/// Unmatches the map-point slots (indexed by the ids given to `histogram`) that the histogram
/// finds inconsistent; returns how many it cleared.
int ClearInconsistentMatches(const RotationHistogram& histogram,
                             std::vector<std::shared_ptr<MapPoint>>& map_points);

}  // namespace hgi::slam
