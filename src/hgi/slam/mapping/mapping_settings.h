#pragma once
// Local mapping; defaults are ORB-SLAM2's monocular ones (LocalMapping.cc).

#include <cstddef>

#include "hgi/io/settings.h"
#include "hgi/slam/data/keyframe.h"

namespace hgi::slam {

struct MappingSettings {
  CovisibilitySettings covisibility;
  // Recent map point culling (MapPointCulling).
  float min_found_ratio = 0.25f;     ///< GetFoundRatio() < 0.25 culls
  int culling_keyframe_span = 2;     ///< after two keyframes a point needs cnThObs observations
  int culling_min_observations = 2;  ///< cnThObs for monocular
  int culling_watch_span = 3;        ///< points older than three keyframes are trusted
  // Triangulation (CreateNewMapPoints).
  std::size_t triangulation_neighbours = 20;  ///< nn = 20 for monocular
  /// ORB-SLAM2 builds ORBmatcher matcher(0.6, false) here but its BoW search applies no ratio:
  /// 1 = no ratio test, as there.
  float triangulation_nn_ratio = 1.0f;
  bool triangulation_check_orientation = false;  ///< ORBmatcher(..., false)
  float min_baseline_depth_ratio = 0.01f;        ///< ratioBaselineDepth < 0.01: skip the pair
  double max_parallax_cos = 0.9998;              ///< cosParallaxRays < 0.9998
  float triangulation_chi2 = 5.991f;             ///< reprojection bound per view (2 dof, 95%)
  float scale_consistency_factor = 1.5f;         ///< ratioFactor = 1.5 * scale factor
  // Duplicate fusion (SearchInNeighbors).
  std::size_t fusion_neighbours = 20;        ///< nn = 20
  std::size_t fusion_second_neighbours = 5;  ///< GetBestCovisibilityKeyFrames(5)
  float fusion_radius = 3.0f;                ///< matcher.Fuse(pKFi, vpMapPointMatches): th = 3
  bool fuse_duplicates = true;               ///< off only for experiments
  // Keyframe culling (KeyFrameCulling).
  bool cull_keyframes = true;     ///< off only for experiments
  int redundancy_observers = 3;   ///< thObs: points seen by three other keyframes
  float redundancy_ratio = 0.9f;  ///< nRedundantObservations > 0.9 nMPs
  /// Live input (ORB-SLAM2's behaviour): a new keyframe interrupts bundle adjustment, and
  /// fusion, bundle adjustment and culling are skipped while keyframes wait. Off for
  /// recordings: every keyframe gets every step, as in sequential mode.
  bool live = false;
  /// Keyframes waiting for local mapping at most (tracking skips a keyframe when full).
  std::size_t queue_capacity = 8;

  static MappingSettings FromSettings(const io::Settings& s);
};

}  // namespace hgi::slam
