#pragma once
// Refines the similarity between two keyframes on their matched points (ORB-SLAM2's
// Optimizer::OptimizeSim3) with Ceres: the points stay fixed in their cameras' frames; each
// match gives the reprojection error of p2 into image 1 through S12 and of p1 into image 2
// through S12^-1, under a Huber kernel. After a first pass the outliers are dropped and the
// rest refined.

#include <vector>

#include "hgi/geometry/se3.h"
#include "hgi/slam/closing/sim3_solver.h"

namespace hgi::slam {

struct Sim3OptimizationSettings {
  double chi2 = 10.0;       ///< Huber threshold and outlier bound (ORB-SLAM2's th2 = 10)
  int iterations = 5;       ///< first pass
  int refine_iterations = 10;  ///< after outliers were dropped (5 when there were none)
  int min_remaining = 10;   ///< fewer inliers than this after the first pass: failure
};

/// Optimises S12 in place; `inliers` (one per match, may be preset to false) is updated.
/// Returns the number of inliers (0 on failure).
int OptimizeSim3(const std::vector<Sim3Match>& matches, const PinholeProjection& camera1,
                 const PinholeProjection& camera2, geometry::Sim3* S12,
                 std::vector<bool>* inliers, const Sim3OptimizationSettings& settings = {});

}  // namespace hgi::slam
