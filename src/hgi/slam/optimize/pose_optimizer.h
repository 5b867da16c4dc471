#pragma once
// Motion-only bundle adjustment of one frame against its matched map points: Levenberg-
// Marquardt on SE(3) with a Huber kernel, in rounds that reclassify every match as inlier or
// outlier by its chi-square (ORB-SLAM's PoseOptimization). A 6-parameter problem, solved
// directly in Eigen: a general solver's set-up would cost more than the solve itself.

#include <Eigen/Core>

#include "hgi/slam/optimize/optimizer_settings.h"

namespace hgi::slam {

class Frame;

/// Refines frame.T_cw from frame.map_points and sets frame.outliers; returns the inlier count.
int OptimizePose(Frame& frame, const PoseOptimizerSettings& settings = {});

}  // namespace hgi::slam
