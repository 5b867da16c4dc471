#include "hgi/slam/closing/sim3_edge_cost.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

namespace hgi::slam::sim3_edge {
namespace {

constexpr double kPi = 3.14159265358979323846;

using AmbientJacobian = Eigen::Matrix<double, 7, 8, Eigen::RowMajor>;
using TangentJacobian = Eigen::Matrix<double, 7, 7>;

struct Evaluation {
  Eigen::Matrix<double, 7, 1> residual;
  TangentJacobian J_i, J_j;  // through the node manifold, as the solver uses them
};

Evaluation Evaluate(const ceres::CostFunction& cost, const NodeBlock& i, const NodeBlock& j) {
  Evaluation e;
  AmbientJacobian A_i, A_j;
  const double* parameters[2] = {i.data, j.data};
  double* jacobians[2] = {A_i.data(), A_j.data()};
  EXPECT_TRUE(cost.Evaluate(parameters, e.residual.data(), jacobians));
  const NodeManifold manifold;
  Eigen::Matrix<double, 8, 7, Eigen::RowMajor> P_i, P_j;
  manifold.PlusJacobian(i.data, P_i.data());
  manifold.PlusJacobian(j.data, P_j.data());
  e.J_i = A_i * P_i;
  e.J_j = A_j * P_j;
  return e;
}

geometry::Sim3 RandomSim3(std::mt19937& rng, double max_angle, double max_log_scale) {
  std::uniform_real_distribution<double> unit(-1, 1);
  const Eigen::Vector3d axis = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
  const double angle = max_angle * 0.5 * (1 + unit(rng));
  return geometry::Sim3(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)),
                        Eigen::Vector3d(20 * unit(rng), 20 * unit(rng), 20 * unit(rng)),
                        std::exp(max_log_scale * unit(rng)));
}

// Analytic against autodiff on one edge; returns the larger relative Jacobian difference.
double CompareAt(const geometry::Sim3& measured, const geometry::Sim3& S_i, const geometry::Sim3& S_j) {
  const Sim3EdgeCost analytic(measured);
  const ceres::AutoDiffCostFunction<Sim3EdgeResidual, 7, 8, 8> autodiff(new Sim3EdgeResidual(measured));
  const NodeBlock i(S_i), j(S_j);
  const Evaluation a = Evaluate(analytic, i, j), b = Evaluate(autodiff, i, j);
  EXPECT_LE((a.residual - b.residual).norm(), 1e-12 * (1 + b.residual.norm()));
  return std::max((a.J_i - b.J_i).norm() / b.J_i.norm(), (a.J_j - b.J_j).norm() / b.J_j.norm());
}

constexpr double kTolerance = 1e-6;  // relative, the agreement the brief asks of the two

TEST(Sim3EdgeCost, MatchesAutoDiffAtRandomPoses) {
  // Rotations up to 170 degrees and scales from e^-1.5 to e^1.5 in the nodes and the measurement,
  // so the error itself has large rotation and scale.
  std::mt19937 rng(7);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double max_angle = 170 * kPi / 180;
    worst = std::max(worst, CompareAt(RandomSim3(rng, max_angle, 1.5), RandomSim3(rng, max_angle, 1.5),
                                      RandomSim3(rng, max_angle, 1.5)));
  }
  std::printf("worst relative Jacobian difference at random poses: %.2g\n", worst);
  EXPECT_LT(worst, kTolerance);
}

TEST(Sim3EdgeCost, MatchesAutoDiffInEveryBranchOfTheLogarithm) {
  // The error E = M S_i S_j^-1 is chosen (M = E S_j S_i^-1) to fall in each of g2o's branches:
  // tiny rotation and scale, tiny scale only, tiny rotation only, neither.
  std::mt19937 rng(11);
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const struct {
    double angle, log_scale;
  } errors[] = {{0, 0}, {1e-7, 1e-8}, {2.5, 1e-7}, {1e-7, 0.7}, {2.9, -0.9}, {1e-4, 1e-4}};
  for (const auto& err : errors) {
    for (int trial = 0; trial < 20; ++trial) {
      const geometry::Sim3 S_i = RandomSim3(rng, kPi, 1), S_j = RandomSim3(rng, kPi, 1);
      const geometry::Sim3 E(Eigen::Quaterniond(Eigen::AngleAxisd(err.angle, axis)),
                             Eigen::Vector3d(1.5, -0.5, 2.0), std::exp(err.log_scale));
      const geometry::Sim3 M = E * S_j * S_i.inverse();
      EXPECT_LT(CompareAt(M, S_i, S_j), kTolerance) << "angle " << err.angle << " log scale " << err.log_scale;
    }
  }
}

TEST(Sim3EdgeCost, FillsOnlyTheRequestedJacobian) {
  // Ceres passes a null Jacobian for a constant block (the fixed loop keyframe).
  std::mt19937 rng(3);
  const geometry::Sim3 M = RandomSim3(rng, 2, 1), S_i = RandomSim3(rng, 2, 1), S_j = RandomSim3(rng, 2, 1);
  const Sim3EdgeCost cost(M);
  const NodeBlock i(S_i), j(S_j);
  const double* parameters[2] = {i.data, j.data};
  AmbientJacobian both_i, both_j, only_j;
  Eigen::Matrix<double, 7, 1> r;
  double* both[2] = {both_i.data(), both_j.data()};
  double* second[2] = {nullptr, only_j.data()};
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), both));
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), second));
  EXPECT_EQ(only_j, both_j);
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), nullptr));
}

}  // namespace
}  // namespace hgi::slam::sim3_edge
