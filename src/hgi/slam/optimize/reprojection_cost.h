#pragma once
// Ceres pieces shared by the bundle adjusters: a pose parameter block [t, q(x y z w)] with a
// left-multiplicative update, and the reprojection residual with analytic Jacobians.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hgi/geometry/se3.h"

namespace hgi::slam {

/// T_cw as 7 numbers: translation, then the quaternion's x, y, z, w (Eigen's coeffs order).
struct PoseBlock {
  double data[7];
  static PoseBlock From(const geometry::SE3& T_cw);
  geometry::SE3 toSE3() const;
};

/// Update x' = (exp(phi) R, exp(phi) t + rho) for a tangent step (rho, phi). Its Jacobian is
/// represented as [I6; 0] and the residuals return tangent-space Jacobians in their first six
/// columns (the seventh is zero), which Ceres multiplies back to the same numbers.
class PoseManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

/// sqrt(information) * (observed - project(T_cw * X)) at pose [t, q] and point X, with the
/// Jacobians in the pose's tangent space (rho, phi) and in X when asked for (either may be
/// null). Shared by the Ceres residual and the matrix-free global BA (schur_bundle_adjuster.h).
void ReprojectionResidual(const double* pose, const double* X, const Eigen::Vector2d& observed,
                          double sqrt_information, double fx, double fy, double cx, double cy,
                          Eigen::Vector2d* residual, Eigen::Matrix<double, 2, 6>* J_pose,
                          Eigen::Matrix<double, 2, 3>* J_point);

/// sqrt(information) * (observed - project(T_cw * X)).
class ReprojectionCost : public ceres::SizedCostFunction<2, 7, 3> {
 public:
  ReprojectionCost(const Eigen::Vector2d& observed, double sqrt_information, double fx, double fy,
                   double cx, double cy)
      : observed_(observed),
        sqrt_information_(sqrt_information),
        fx_(fx),
        fy_(fy),
        cx_(cx),
        cy_(cy) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector2d observed_;
  double sqrt_information_, fx_, fy_, cx_, cy_;
};

}  // namespace hgi::slam
