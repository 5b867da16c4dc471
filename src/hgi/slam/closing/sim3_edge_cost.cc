#include "hgi/slam/closing/sim3_edge_cost.h"

#include <cmath>

namespace hgi::slam::sim3_edge {

namespace {

using Mat3d = Eigen::Matrix3d;
using Vec3d = Eigen::Vector3d;
using Jet2 = ceres::Jet<double, 2>;  // derivatives in (theta, sigma)

/// Below this angle the inverse left Jacobian's coefficient uses its series: the closed form
/// 1/theta^2 - (1 + cos)/(2 theta sin) cancels (a numerical, not an algorithmic, choice).
constexpr double kSeriesAngle = 1e-3;

// Inverse of SO(3)'s left Jacobian: Log(Exp(d) Exp(omega)) ~ omega + LeftJacobianInverse(omega) d.
Mat3d LeftJacobianInverse(const Vec3d& omega) {
  const double theta = omega.norm();
  const Mat3d Omega = HatT(omega);
  const double k = theta < kSeriesAngle
                       ? 1.0 / 12.0 + theta * theta / 720.0
                       : 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Mat3d::Identity() - 0.5 * Omega + k * Omega * Omega;
}

// Ceres' EigenQuaternionManifold::PlusJacobian at x = (x y z w): d(Exp(delta) x)/d delta, 4x3.
Eigen::Matrix<double, 4, 3> QuaternionPlusJacobian(const double* x) {
  Eigen::Matrix<double, 4, 3> P;
  P << x[3], x[2], -x[1],
      -x[2], x[3], x[0],
       x[1], -x[0], x[3],
      -x[0], -x[1], -x[2];
  return P;
}

// How one node moves the error's parts: rotation vector, translation, log scale, per tangent
// column (rotation phi applied on the left, translation, log scale).
struct ErrorDerivatives {
  Mat3d omega_phi;  // d omega / d phi
  Mat3d t_phi, t_t;
  Vec3d t_sigma;
  double sigma_sigma;
};

}  // namespace

bool Sim3EdgeCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const double* x_i = parameters[0];
  const double* x_j = parameters[1];
  residual_(x_i, x_j, residuals);
  if (!jacobians || (!jacobians[0] && !jacobians[1])) return true;

  const geometry::Sim3& M = residual_.S_ji;
  const SimT<double> measured{M.rotation(), M.translation(), M.scale()};
  const SimT<double> S_i = FromBlock(x_i), S_j = FromBlock(x_j);
  const SimT<double> error = measured * S_i * S_j.inverse();
  const Vec3d omega(residuals[0], residuals[1], residuals[2]);
  const Vec3d upsilon(residuals[3], residuals[4], residuals[5]);
  const double sigma = residuals[6];
  const double theta = omega.norm();

  // upsilon = W(omega, sigma)^-1 t_e. A, B, C and their derivatives in theta and sigma come
  // from the residual's own coefficient code (same branches), differentiated forward.
  Jet2 s_jet(error.s);
  s_jet.v[1] = error.s;  // s = exp(sigma)
  Jet2 A, B, C;
  Sim3LogCoefficients(Jet2(theta, 0), Jet2(sigma, 1), s_jet, &A, &B, &C);
  const Mat3d Omega = HatT(omega);
  const Mat3d Omega2 = Omega * Omega;
  const Mat3d W = A.a * Omega + B.a * Omega2 + C.a * Mat3d::Identity();
  const Mat3d W_inv = W.inverse();
  const Vec3d Ou = Omega * upsilon, O2u = Omega2 * upsilon;
  // Columns k: (dW / d omega_k) upsilon; then (dW / d sigma) upsilon.
  Mat3d W_omega_u = -A.a * HatT<double>(upsilon) - B.a * (HatT<double>(omega.cross(upsilon)) + Omega * HatT<double>(upsilon));
  if (theta > 0) W_omega_u += (A.v[0] * Ou + B.v[0] * O2u + C.v[0] * upsilon) * (omega / theta).transpose();
  const Vec3d W_sigma_u = A.v[1] * Ou + B.v[1] * O2u + C.v[1] * upsilon;

  // error = M S_i S_j^-1: R_e = R_m R_i R_j^T, t_e = s_m R_m (t_i - s_ij R_i R_j^T t_j) + t_m,
  // s_e = s_m s_i / s_j. Exp(phi) R_i makes R_e Exp(R_m phi) R_e; Exp(phi) R_j makes it
  // R_e Exp(-phi).
  const Mat3d R_m = measured.q.toRotationMatrix();
  const Mat3d R_e = error.q.toRotationMatrix();
  const double s_m = measured.s, s_ij = S_i.s / S_j.s, s_e = error.s;
  const Vec3d u = S_i.q * (S_j.q.conjugate() * S_j.t);  // R_i R_j^T t_j
  const Vec3d t_j = S_j.t;
  const Mat3d Jl_inv = LeftJacobianInverse(omega);

  const auto fill = [&](const ErrorDerivatives& d, const double* x, double* out) {
    Eigen::Matrix<double, 7, 7> J = Eigen::Matrix<double, 7, 7>::Zero();  // tangent columns
    J.block<3, 3>(0, 0) = d.omega_phi;
    J.block<3, 3>(3, 0) = W_inv * (d.t_phi - W_omega_u * d.omega_phi);
    J.block<3, 3>(3, 3) = W_inv * d.t_t;
    J.block<3, 1>(3, 6) = W_inv * (d.t_sigma - W_sigma_u * d.sigma_sigma);
    J(6, 6) = d.sigma_sigma;
    Eigen::Map<Eigen::Matrix<double, 7, 8, Eigen::RowMajor>> ambient(out);
    // The quaternion tangent delta rotates by phi = 2 delta. Ambient = tangent P^T, with
    // P^T P = I at a unit quaternion, so Ceres' product with P gives the tangent Jacobian back.
    ambient.leftCols<4>() = 2.0 * J.leftCols<3>() * QuaternionPlusJacobian(x).transpose();
    ambient.rightCols<4>() = J.rightCols<4>();
  };
  if (jacobians[0]) {
    const ErrorDerivatives d{Jl_inv * R_m, s_m * s_ij * R_m * HatT<double>(u), s_m * R_m,
                             -s_m * s_ij * (R_m * u), 1.0};
    fill(d, x_i, jacobians[0]);
  }
  if (jacobians[1]) {
    const ErrorDerivatives d{-Jl_inv.transpose(), -s_e * R_e * HatT<double>(t_j), -s_e * R_e,
                             s_m * s_ij * (R_m * u), -1.0};
    fill(d, x_j, jacobians[1]);
  }
  return true;
}

}  // namespace hgi::slam::sim3_edge
