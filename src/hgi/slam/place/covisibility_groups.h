#pragma once
// ORB-SLAM2's grouping of place candidates (KeyFrameDatabase::DetectLoopCandidates and
// DetectRelocalizationCandidates): each candidate's score is accumulated over its best covisible
// keyframes that scored too, and the group is represented by its best-scoring member. Shared
// by relocalisation and the ORB loop source.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

namespace hgi::slam {

class KeyFrame;

struct CovisibilityGroup {
  std::shared_ptr<KeyFrame> best;  ///< the best-scoring keyframe of the group
  double accumulated = 0;          ///< the scores of the member and its scoring neighbours
};

/// Groups of `members` (each scored in `score_of`, which may hold more keyframes that count only
/// as neighbours), with their `covisibles` best covisible keyframes. Returns the groups whose
/// accumulated score exceeds `min_accumulated_ratio` of the best, best first (ties: lower
/// keyframe id), each representative once. `member_accumulated`, when given, receives each
/// member's group score (in the order of `members`) and `best_accumulated` the best of them.
std::vector<CovisibilityGroup> RankCovisibilityGroups(
    const std::vector<std::shared_ptr<KeyFrame>>& members,
    const std::unordered_map<std::uint64_t, double>& score_of, std::size_t covisibles,
    double min_accumulated_ratio, std::vector<double>* member_accumulated = nullptr,
    double* best_accumulated_out = nullptr);

}  // namespace hgi::slam
