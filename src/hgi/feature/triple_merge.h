#pragma once
// Triple merge of the HGI paper: an HGI frame is the centre t of three consecutive frames
// (t-1, t, t+1); its geometric set is the union of the three frames' filtered features, thinned
// by removing the most redundant descriptors until it is as large as the centre frame's
// SuperPoint set was before filtering. Features seen in several frames are kept once, and
// features that only a neighbour frame saw enrich the centre's description of the place.

#include <cstddef>
#include <vector>

#include "hgi/feature/geometric_features.h"

namespace hgi::feature {

/// Frame a merged feature came from.
enum class TripleSource : int { kPrevious = 0, kCentre = 1, kNext = 2 };

struct MergedFeatures {
  GeometricFeatures features;        ///< keypoints in their own frame's image coordinates
  std::vector<TripleSource> source;  ///< one per feature
};

/// Union of the three sets, thinned to `target_count` (kept whole when it is not larger).
/// Redundancy of a descriptor = its highest cosine similarity to a still-kept descriptor of
/// another frame. The highest redundancy is always shared by a pair; of the two, the one whose
/// next-highest similarity is higher goes (on a tie, a neighbour frame's before the centre's),
/// and the others' redundancy is updated, until `target_count` remain. So a point seen in
/// several frames is kept once, and the least redundant single-frame points fill the rest.
/// Output order: previous, centre, next, each in input order.
MergedFeatures TripleMerge(const GeometricFeatures& previous, const GeometricFeatures& centre,
                           const GeometricFeatures& next, std::size_t target_count);

}  // namespace hgi::feature
