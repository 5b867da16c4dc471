#pragma once
// Umeyama alignment (least-squares similarity between point sets) and the ATE it leaves; a
// local copy for SLAM tests and `run` until the evaluation module provides it.

#include <vector>

#include <Eigen/Core>

#include "hgi/geometry/se3.h"

namespace hgi::slam::testing {

/// The similarity S minimising sum |target_i - S * source_i|^2 (scale fixed to 1 unless
/// `with_scale`).
geometry::Sim3 UmeyamaAlignment(const std::vector<Eigen::Vector3d>& source,
                                const std::vector<Eigen::Vector3d>& target, bool with_scale = true);
/// RMSE of target_i - S * source_i.
double AlignedRmse(const geometry::Sim3& S, const std::vector<Eigen::Vector3d>& source,
                   const std::vector<Eigen::Vector3d>& target);

}  // namespace hgi::slam::testing
