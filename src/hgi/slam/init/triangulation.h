#pragma once
// Linear (DLT) triangulation of one point seen by two cameras (Hartley-Zisserman 12.2).

#include <Eigen/Core>

namespace hgi::slam {

/// P1, P2: 3x4 projection matrices; x1, x2: the point's image coordinates in the matching
/// coordinate system (pixels for K[R|t], normalised coordinates for [R|t]). The result may be
/// non-finite for degenerate input (check with allFinite()).
Eigen::Vector3d TriangulateLinear(const Eigen::Matrix<double, 3, 4>& P1,
                                  const Eigen::Matrix<double, 3, 4>& P2, const Eigen::Vector2d& x1,
                                  const Eigen::Vector2d& x2);

}  // namespace hgi::slam
