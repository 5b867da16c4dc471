#pragma once
// The ORB searches of loop closing (ORB-SLAM2's ORBmatcher SearchByBoW between keyframes,
// SearchBySim3, SearchByProjection with a similarity and Fuse with a similarity).

#include <memory>
#include <vector>

#include "hgi/geometry/se3.h"
#include "hgi/slam/match/matcher_settings.h"
#include "hgi/slam/match/orb_matcher.h"

namespace hgi::slam {

class KeyFrame;
class Map;
class MapPoint;

/// One slot per keypoint of the first keyframe: the second keyframe's point matched to it.
using PointMatches = std::vector<std::shared_ptr<MapPoint>>;

/// Matches the map points of kf1 and kf2 by descriptor within each group of keypoints
/// (features under one vocabulary node; all against all without groups): ratio test,
/// TH_LOW and the rotation consistency check.
PointMatches SearchKeyFrames(const KeyFrame& kf1, const KeyFrame& kf2,
                             const std::vector<FeatureGroup>& groups, float nn_ratio,
                             bool check_orientation, const MatcherSettings& settings);

/// Finds more matches between kf1 and kf2 by projecting each one's unmatched points into the
/// other through S12 (windows of `radius` pixels scaled by level); keeps mutual matches.
/// Returns the number added to `matches12`.
int SearchBySim3(const KeyFrame& kf1, const KeyFrame& kf2, PointMatches* matches12,
                 const geometry::Sim3& S12, float radius, const MatcherSettings& settings);

/// Projects `points` into the keyframe through the similarity S_cw and matches those not yet
/// in `matches` (TH_LOW). Returns the number added.
int SearchByProjectionSim3(const KeyFrame& keyframe, const geometry::Sim3& S_cw,
                           const std::vector<std::shared_ptr<MapPoint>>& points,
                           PointMatches* matches, float radius, const MatcherSettings& settings);

/// ORB-SLAM3's FindMatchesByProjection: fresh matches of `points` in the keyframe through S_cw,
/// within `radius` pixels and a best distance up to TH_LOW * hamming_ratio.
PointMatches FindMatchesByProjection(const KeyFrame& keyframe, const geometry::Sim3& S_cw,
                                     const std::vector<std::shared_ptr<MapPoint>>& points,
                                     float radius, float hamming_ratio,
                                     const MatcherSettings& settings);

/// Loop fusion: projects `points` through S_cw into the keyframe; where a keypoint already has
/// a point, that point is to be replaced by the projected one (returned per input point,
/// null when none), otherwise the observation is added. Returns the replacements.
std::vector<std::shared_ptr<MapPoint>> FuseSim3(const std::shared_ptr<KeyFrame>& keyframe,
                                                const geometry::Sim3& S_cw,
                                                const std::vector<std::shared_ptr<MapPoint>>& points,
                                                float radius, const MatcherSettings& settings);

}  // namespace hgi::slam
