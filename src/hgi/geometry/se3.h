#pragma once
// Rigid and similarity transforms on Eigen. Poses are camera-to-world (T_wc) unless a name says
// otherwise, as in the KITTI, TUM and EuRoC ground-truth files.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hgi::geometry {

/// Rigid transform x' = R x + t.
class SE3 {
 public:
  SE3() : q_(Eigen::Quaterniond::Identity()), t_(Eigen::Vector3d::Zero()) {}
  SE3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : q_(q.normalized()), t_(t) {}
  SE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) : q_(Eigen::Quaterniond(R).normalized()), t_(t) {}
  /// From a 4x4 or the top 3x4 of a homogeneous matrix.
  static SE3 FromMatrix(const Eigen::Matrix4d& T) { return SE3(Eigen::Matrix3d(T.topLeftCorner<3, 3>()), T.topRightCorner<3, 1>()); }
  static SE3 FromMatrix3x4(const Eigen::Matrix<double, 3, 4>& T) { return SE3(Eigen::Matrix3d(T.leftCols<3>()), T.col(3)); }
  /// Exponential map of a twist (rho, phi): translation part first, rotation vector second.
  static SE3 Exp(const Eigen::Matrix<double, 6, 1>& xi);

  const Eigen::Quaterniond& rotation() const { return q_; }
  Eigen::Matrix3d rotationMatrix() const { return q_.toRotationMatrix(); }
  const Eigen::Vector3d& translation() const { return t_; }
  Eigen::Vector3d& translation() { return t_; }
  void setRotation(const Eigen::Quaterniond& q) { q_ = q.normalized(); }

  Eigen::Matrix4d matrix() const;
  Eigen::Matrix<double, 3, 4> matrix3x4() const { return matrix().topRows<3>(); }
  SE3 inverse() const;
  SE3 operator*(const SE3& other) const { return SE3(q_ * other.q_, q_ * other.t_ + t_); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return q_ * p + t_; }
  /// Rotation angle in radians, in [0, pi].
  double rotationAngle() const;
  /// Logarithm as (rho, phi), inverse of Exp.
  Eigen::Matrix<double, 6, 1> Log() const;

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d t_;
};

/// Similarity transform x' = s R x + t (monocular alignment, loop correction).
class Sim3 {
 public:
  Sim3() : q_(Eigen::Quaterniond::Identity()), t_(Eigen::Vector3d::Zero()), s_(1.0) {}
  Sim3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t, double s) : q_(q.normalized()), t_(t), s_(s) {}
  Sim3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double s) : q_(Eigen::Quaterniond(R).normalized()), t_(t), s_(s) {}
  explicit Sim3(const SE3& T) : q_(T.rotation()), t_(T.translation()), s_(1.0) {}

  const Eigen::Quaterniond& rotation() const { return q_; }
  Eigen::Matrix3d rotationMatrix() const { return q_.toRotationMatrix(); }
  const Eigen::Vector3d& translation() const { return t_; }
  double scale() const { return s_; }

  Eigen::Matrix4d matrix() const;
  Sim3 inverse() const;
  Sim3 operator*(const Sim3& o) const { return Sim3(q_ * o.q_, s_ * (q_ * o.t_) + t_, s_ * o.s_); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return s_ * (q_ * p) + t_; }
  /// Applies this similarity to a camera-to-world pose: rotation composed, position mapped.
  SE3 transformPose(const SE3& T_wc) const { return SE3(q_ * T_wc.rotation(), (*this) * T_wc.translation()); }

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d t_;
  double s_;
};

/// Skew-symmetric matrix of v (v x w == Hat(v) * w).
Eigen::Matrix3d Hat(const Eigen::Vector3d& v);

}  // namespace hgi::geometry
