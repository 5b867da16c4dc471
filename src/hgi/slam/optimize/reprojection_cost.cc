#include "hgi/slam/optimize/reprojection_cost.h"

namespace hgi::slam {

PoseBlock PoseBlock::From(const geometry::SE3& T_cw) {
  PoseBlock b;
  const Eigen::Vector3d& t = T_cw.translation();
  const Eigen::Quaterniond& q = T_cw.rotation();
  b.data[0] = t.x();
  b.data[1] = t.y();
  b.data[2] = t.z();
  b.data[3] = q.x();
  b.data[4] = q.y();
  b.data[5] = q.z();
  b.data[6] = q.w();
  return b;
}

geometry::SE3 PoseBlock::toSE3() const {
  return geometry::SE3(Eigen::Quaterniond(data[6], data[3], data[4], data[5]),
                       Eigen::Vector3d(data[0], data[1], data[2]));
}

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Vector3d> t(x);
  const Eigen::Map<const Eigen::Quaterniond> q(x + 3);
  const Eigen::Map<const Eigen::Vector3d> rho(delta), phi(delta + 3);
  const double angle = phi.norm();
  const Eigen::Quaterniond dq = angle < 1e-12
                                    ? Eigen::Quaterniond::Identity()
                                    : Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
  Eigen::Map<Eigen::Vector3d> t_out(x_plus_delta);
  Eigen::Map<Eigen::Quaterniond> q_out(x_plus_delta + 3);
  t_out = dq * t + rho;
  q_out = (dq * q).normalized();
  return true;
}

bool PoseManifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topRows<6>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Eigen::Vector3d> tx(x), ty(y);
  const Eigen::Map<const Eigen::Quaterniond> qx(x + 3), qy(y + 3);
  const Eigen::Quaterniond dq = qy * qx.conjugate();
  const Eigen::AngleAxisd aa(dq);
  Eigen::Map<Eigen::Vector3d> rho(y_minus_x), phi(y_minus_x + 3);
  phi = aa.angle() * aa.axis();
  rho = ty - dq * tx;
  return true;
}

bool PoseManifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.leftCols<6>().setIdentity();
  return true;
}

void ReprojectionResidual(const double* pose, const double* X_w, const Eigen::Vector2d& observed,
                          double sqrt_information, double fx, double fy, double cx, double cy,
                          Eigen::Vector2d* residual, Eigen::Matrix<double, 2, 6>* J_pose,
                          Eigen::Matrix<double, 2, 3>* J_point) {
  const Eigen::Map<const Eigen::Vector3d> t(pose);
  const Eigen::Map<const Eigen::Quaterniond> q(pose + 3);
  const Eigen::Map<const Eigen::Vector3d> X(X_w);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d p = R * X + t;
  // Points behind the camera keep a finite residual; the depth test removes them afterwards.
  constexpr double kMinDepth = 1e-6;
  const double z = p.z() > kMinDepth ? p.z() : kMinDepth;
  const double iz = 1.0 / z, iz2 = iz * iz;
  (*residual)[0] = sqrt_information * (observed.x() - (fx * p.x() * iz + cx));
  (*residual)[1] = sqrt_information * (observed.y() - (fy * p.y() * iz + cy));
  if (!J_pose && !J_point) return;
  Eigen::Matrix<double, 2, 3> de_dp;
  de_dp << fx * iz, 0, -fx * p.x() * iz2, 0, fy * iz, -fy * p.y() * iz2;
  de_dp *= -sqrt_information;
  if (J_pose) {
    J_pose->leftCols<3>() = de_dp;
    J_pose->rightCols<3>() = -de_dp * geometry::Hat(p);
  }
  if (J_point) *J_point = de_dp * R;
}

bool ReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  Eigen::Vector2d r;
  Eigen::Matrix<double, 2, 6> J_pose;
  Eigen::Matrix<double, 2, 3> J_point;
  const bool pose = jacobians && jacobians[0], point = jacobians && jacobians[1];
  ReprojectionResidual(parameters[0], parameters[1], observed_, sqrt_information_, fx_, fy_, cx_,
                       cy_, &r, pose ? &J_pose : nullptr, point ? &J_point : nullptr);
  residuals[0] = r[0];
  residuals[1] = r[1];
  if (pose) {
    Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> J(jacobians[0]);
    J.leftCols<6>() = J_pose;
    J.col(6).setZero();
  }
  if (point) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(jacobians[1]);
    J = J_point;
  }
  return true;
}

}  // namespace hgi::slam
