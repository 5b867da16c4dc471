#pragma once
// Geometric diversity filter of the HGI paper: a keypoint in a crowded neighbourhood whose
// descriptor is, on average, too similar to its neighbours' is discarded, so that repetitive
// texture (foliage, fences, road marks) does not flood the bag of words.

#include <string>
#include <vector>

#include "hgi/feature/geometric_features.h"

namespace hgi::feature {

/// How the neighbourhood threshold T is read; the paper's equation is ambiguous.
enum class DiversityDistance {
  kSquared,  ///< neighbours satisfy |k_i - k|^2 < T (the equation as written: radius sqrt(T))
  kPlain,    ///< neighbours satisfy |k_i - k| < T (radius T)
};
DiversityDistance ParseDiversityDistance(const std::string& name);  // "squared" or "plain"
std::string ToString(DiversityDistance distance);

struct DiversitySettings {
  double T = 50;       ///< HGI.Diversity.T, px^2 or px (HGI paper: 50)
  int N = 10;          ///< HGI.Diversity.N, neighbours needed to test a keypoint (paper: 10)
  double s_min = 0.6;  ///< HGI.Diversity.sMin, mean cosine similarity limit (paper: 0.6)
  /// HGI.Diversity.distance. Plain by default: with SuperPoint's NMS radius 4 the squared
  /// reading (radius 7 px) can never hold more than N = 10 neighbours, so the filter would do
  /// nothing; docs/FEATURES.md gives the measured discard rates of both readings.
  DiversityDistance distance = DiversityDistance::kPlain;
};

/// What the filter saw, to compare the readings of T.
struct DiversityStats {
  int tested = 0;  ///< keypoints with more than N neighbours
  int discarded = 0;
  int max_neighbours = 0;
};

/// Indices of the keypoints the filter keeps, ascending. Every decision is made on the input
/// set (a discarded keypoint still counts as a neighbour of the others), so the result does
/// not depend on the keypoint order. Keypoints are compared in the coordinates they are given.
std::vector<int> DiversityFilterIndices(const GeometricFeatures& features,
                                        const DiversitySettings& settings,
                                        DiversityStats* stats = nullptr);

inline GeometricFeatures DiversityFilter(const GeometricFeatures& features,
                                         const DiversitySettings& settings) {
  return features.select(DiversityFilterIndices(features, settings));
}

}  // namespace hgi::feature
