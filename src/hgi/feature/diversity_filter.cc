#include "hgi/feature/diversity_filter.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hgi/util/error.h"

namespace hgi::feature {

DiversityDistance ParseDiversityDistance(const std::string& name) {
  if (name == "squared") return DiversityDistance::kSquared;
  if (name == "plain") return DiversityDistance::kPlain;
  throw InputError("", "unknown diversity distance '" + name + "' (expected squared or plain)");
}

std::string ToString(DiversityDistance distance) {
  return distance == DiversityDistance::kSquared ? "squared" : "plain";
}

std::vector<int> DiversityFilterIndices(const GeometricFeatures& f, const DiversitySettings& s,
                                        DiversityStats* stats) {
  DiversityStats local;
  const int n = static_cast<int>(f.size());
  CV_Assert(f.descriptors.rows == n && (n == 0 || f.descriptors.type() == CV_32F));
  const double radius_squared = s.distance == DiversityDistance::kSquared ? s.T : s.T * s.T;

  // Sorting by x lets each keypoint scan only the keypoints within the radius along x.
  std::vector<int> by_x(static_cast<std::size_t>(n));
  std::iota(by_x.begin(), by_x.end(), 0);
  std::sort(by_x.begin(), by_x.end(),
            [&](int a, int b) { return f.keypoints[a].pt.x < f.keypoints[b].pt.x; });
  std::vector<double> norms(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) norms[i] = cv::norm(f.descriptors.row(i), cv::NORM_L2);

  const double radius = std::sqrt(radius_squared);
  std::vector<int> kept;
  std::vector<int> neighbours;
  for (int rank = 0; rank < n; ++rank) {
    const int i = by_x[rank];
    const cv::Point2f p = f.keypoints[i].pt;
    neighbours.clear();
    for (int dir : {-1, 1}) {
      for (int r = rank + dir; r >= 0 && r < n; r += dir) {
        const cv::Point2f q = f.keypoints[by_x[r]].pt;
        if (std::abs(q.x - p.x) >= radius) break;
        const double dx = q.x - p.x, dy = q.y - p.y;
        if (dx * dx + dy * dy < radius_squared) neighbours.push_back(by_x[r]);
      }
    }
    local.max_neighbours = std::max(local.max_neighbours, static_cast<int>(neighbours.size()));
    if (static_cast<int>(neighbours.size()) <= s.N) {
      kept.push_back(i);
      continue;
    }
    ++local.tested;
    double similarity = 0;
    const cv::Mat di = f.descriptors.row(i);
    for (int j : neighbours) {
      const double denom = norms[i] * norms[j];
      if (denom > 0) similarity += di.dot(f.descriptors.row(j)) / denom;
    }
    if (similarity / static_cast<double>(neighbours.size()) <= s.s_min)
      kept.push_back(i);
    else
      ++local.discarded;
  }
  std::sort(kept.begin(), kept.end());
  if (stats) *stats = local;
  return kept;
}

}  // namespace hgi::feature
