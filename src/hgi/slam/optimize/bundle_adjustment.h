#pragma once
// Bundle adjustment with Ceres: keyframe poses and map point positions refined together under
// a Huber kernel on the scale-weighted reprojection error.
//  - Local BA (ORB-SLAM's LocalBundleAdjustment): a keyframe and its covisible keyframes are
//    free, keyframes that see the same points but are not covisible enough are fixed; after a
//    robust pass, outliers are dropped and the rest refined without the kernel; observations
//    that stay outliers are removed from the map.
//  - Global BA: every keyframe and point, the first keyframe fixed (the two-view map).

#include <atomic>
#include <memory>

#include "hgi/slam/optimize/optimizer_settings.h"

namespace hgi::slam {

class KeyFrame;
class Map;

struct LocalBundleAdjustmentStats {
  int local_keyframes = 0, fixed_keyframes = 0, points = 0, observations = 0;
  int outliers_removed = 0;
  bool aborted = false;
};

/// `abort` (may be null) stops the solver early when set (a new keyframe is waiting).
/// Results are written under map.update_mutex.
LocalBundleAdjustmentStats LocalBundleAdjustment(const std::shared_ptr<KeyFrame>& keyframe,
                                                 Map& map, const std::atomic<bool>* abort,
                                                 const BundleAdjustmentSettings& settings = {});

/// Refines every keyframe and point of the map; the keyframe with the smallest id is fixed.
/// The caller holds map.update_mutex (or no other thread uses the map yet).
void GlobalBundleAdjustment(Map& map, int iterations,
                            const BundleAdjustmentSettings& settings = {});

}  // namespace hgi::slam
