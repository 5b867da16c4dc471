#pragma once
// The Sim(3) relative-pose edge of the pose graph: residual log(S_ji S_iw S_jw^-1) (g2o's
// EdgeSim3) over two node blocks of 8 numbers, q (x y z w), t, log s, on the manifold
// EigenQuaternion x R^4. The residual is templated (one definition for the autodiff cost and
// the analytic one); the analytic cost adds closed-form Jacobians, which are half the
// essential graph's time with autodiff (docs/BENCHMARKS.md).

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hgi/geometry/se3.h"

namespace hgi::slam::sim3_edge {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

template <typename T>
Mat3<T> HatT(const Vec3<T>& v) {
  Mat3<T> m;
  m << T(0), -v.z(), v.y(), v.z(), T(0), -v.x(), -v.y(), v.x(), T(0);
  return m;
}

/// Below this rotation angle or |log scale| the logarithm uses g2o's limit coefficients.
constexpr double kLogEpsilon = 1e-5;  // g2o Sim3::log's eps

/// W = A Omega + B Omega^2 + C I of the Sim(3) logarithm (the left Jacobian's translation
/// block) as g2o's Sim3::log computes A, B, C, branches included; s = exp(sigma).
template <typename T>
void Sim3LogCoefficients(const T& theta, const T& sigma, const T& s, T* A, T* B, T* C) {
  if (ceres::abs(sigma) < T(kLogEpsilon)) {
    *C = T(1);
    if (theta < T(kLogEpsilon)) {
      *A = T(0.5);
      *B = T(1.0 / 6.0);
    } else {
      const T theta2 = theta * theta;
      *A = (T(1) - ceres::cos(theta)) / theta2;
      *B = (theta - ceres::sin(theta)) / (theta2 * theta);
    }
  } else {
    *C = (s - T(1)) / sigma;
    if (theta < T(kLogEpsilon)) {
      const T sigma2 = sigma * sigma;
      *A = ((sigma - T(1)) * s + T(1)) / sigma2;
      *B = ((T(0.5) * sigma2 - sigma + T(1)) * s - T(1)) / (sigma2 * sigma);
    } else {
      const T a = s * ceres::sin(theta), b = s * ceres::cos(theta);
      const T theta2 = theta * theta, sigma2 = sigma * sigma, c = theta2 + sigma2;
      *A = (a * sigma + (T(1) - b) * theta) / (theta * c);
      *B = (*C - ((b - T(1)) * sigma + a * theta) / c) / theta2;
    }
  }
}

/// log of (q, t, s) (g2o's Sim3::log): writes omega (3), upsilon (3), sigma (1).
template <typename T>
void Sim3LogT(const Eigen::Quaternion<T>& q, const Vec3<T>& t, const T& s, T* out) {
  const T sigma = ceres::log(s);
  T q_data[4] = {q.w(), q.x(), q.y(), q.z()};
  // Shortest rotation: q and -q are the same rotation.
  if (q.w() < T(0))
    for (T& c : q_data) c = -c;
  Vec3<T> omega;
  ceres::QuaternionToAngleAxis(q_data, omega.data());
  const T theta = omega.norm();
  const Mat3<T> Omega = HatT(omega);
  T A, B, C;
  Sim3LogCoefficients(theta, sigma, s, &A, &B, &C);
  const Mat3<T> W = A * Omega + B * Omega * Omega + C * Mat3<T>::Identity();
  const Vec3<T> upsilon = W.inverse() * t;
  for (int k = 0; k < 3; ++k) out[k] = omega[k], out[3 + k] = upsilon[k];
  out[6] = sigma;
}

/// A node as 8 numbers: q (x y z w), t, log s.
struct NodeBlock {
  double data[8];
  explicit NodeBlock(const geometry::Sim3& S) {
    const Eigen::Quaterniond& q = S.rotation();
    data[0] = q.x(), data[1] = q.y(), data[2] = q.z(), data[3] = q.w();
    for (int k = 0; k < 3; ++k) data[4 + k] = S.translation()[k];
    data[7] = std::log(S.scale());
  }
  geometry::Sim3 toSim3() const {
    return geometry::Sim3(Eigen::Quaterniond(data[3], data[0], data[1], data[2]),
                          Eigen::Vector3d(data[4], data[5], data[6]), std::exp(data[7]));
  }
};

/// The node block's manifold: quaternion (Ceres' left-multiplied exponential) x R^4.
using NodeManifold = ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<4>>;

template <typename T>
struct SimT {
  Eigen::Quaternion<T> q;
  Vec3<T> t;
  T s;
  SimT operator*(const SimT& o) const { return {q * o.q, s * (q * o.t) + t, s * o.s}; }
  SimT inverse() const {
    const Eigen::Quaternion<T> qi = q.conjugate();
    return {qi, -(qi * t) / s, T(1) / s};
  }
};

template <typename T>
SimT<T> FromBlock(const T* d) {
  return {Eigen::Quaternion<T>(d[3], d[0], d[1], d[2]), Vec3<T>(d[4], d[5], d[6]), ceres::exp(d[7])};
}

/// The residual as a functor (AutoDiffCostFunction<Sim3EdgeResidual, 7, 8, 8>).
struct Sim3EdgeResidual {
  explicit Sim3EdgeResidual(const geometry::Sim3& measured) : S_ji(measured) {}
  template <typename T>
  bool operator()(const T* node_i, const T* node_j, T* residuals) const {
    const SimT<T> measured{S_ji.rotation().cast<T>(), S_ji.translation().cast<T>(), T(S_ji.scale())};
    const SimT<T> error = measured * FromBlock(node_i) * FromBlock(node_j).inverse();
    Sim3LogT(error.q, error.t, error.s, residuals);
    return true;
  }
  geometry::Sim3 S_ji;
};

/// The same residual with closed-form Jacobians (rows: residual, columns: the 8 ambient
/// numbers of each block; their tangent projection is the exact derivative of the residual).
class Sim3EdgeCost : public ceres::SizedCostFunction<7, 8, 8> {
 public:
  explicit Sim3EdgeCost(const geometry::Sim3& measured) : residual_(measured) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Sim3EdgeResidual residual_;
};

}  // namespace hgi::slam::sim3_edge
