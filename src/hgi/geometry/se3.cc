#include "hgi/geometry/se3.h"

#include <algorithm>
#include <cmath>

namespace hgi::geometry {

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

namespace {
// Left Jacobian of SO(3) and its inverse, for the SE(3) exponential and logarithm.
Eigen::Matrix3d LeftJacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = Hat(phi);
  if (theta < 1e-8) return Eigen::Matrix3d::Identity() + 0.5 * W;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1 - std::cos(theta)) / t2 * W +
         (theta - std::sin(theta)) / (t2 * theta) * W * W;
}
}  // namespace

SE3 SE3::Exp(const Eigen::Matrix<double, 6, 1>& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  const double theta = phi.norm();
  Eigen::Quaterniond q = theta < 1e-12 ? Eigen::Quaterniond::Identity()
                                       : Eigen::Quaterniond(Eigen::AngleAxisd(theta, phi / theta));
  return SE3(q, LeftJacobian(phi) * rho);
}

Eigen::Matrix<double, 6, 1> SE3::Log() const {
  Eigen::AngleAxisd aa(q_);
  Eigen::Vector3d phi = aa.angle() * aa.axis();
  if (aa.angle() > M_PI) phi = (aa.angle() - 2 * M_PI) * aa.axis();
  Eigen::Matrix<double, 6, 1> xi;
  xi.head<3>() = LeftJacobian(phi).inverse() * t_;
  xi.tail<3>() = phi;
  return xi;
}

Eigen::Matrix4d SE3::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = q_.toRotationMatrix();
  T.topRightCorner<3, 1>() = t_;
  return T;
}

SE3 SE3::inverse() const {
  const Eigen::Quaterniond qi = q_.conjugate();
  return SE3(qi, -(qi * t_));
}

double SE3::rotationAngle() const {
  // Angle from the trace, clamped, as evo's so3_log_angle does (robust near 0 and pi).
  const double c = std::clamp((q_.toRotationMatrix().trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

Eigen::Matrix4d Sim3::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = s_ * q_.toRotationMatrix();
  T.topRightCorner<3, 1>() = t_;
  return T;
}

Sim3 Sim3::inverse() const {
  const Eigen::Quaterniond qi = q_.conjugate();
  return Sim3(qi, -(qi * t_) / s_, 1.0 / s_);
}

}  // namespace hgi::geometry
