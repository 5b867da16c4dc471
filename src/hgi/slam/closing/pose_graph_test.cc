#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hgi/slam/closing/closing_settings.h"
#include "hgi/slam/closing/pose_graph.h"

namespace hgi::slam {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Sim3Log, MatchesItsParts) {
  // Pure scale and pure rotation have closed-form logarithms.
  const auto scale =
      Sim3Log(geometry::Sim3(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 2.0));
  EXPECT_NEAR(scale[6], std::log(2.0), 1e-12);
  EXPECT_NEAR(scale.head<6>().norm(), 0, 1e-12);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  const auto rot = Sim3Log(geometry::Sim3(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, axis)),
                                          Eigen::Vector3d::Zero(), 1.0));
  EXPECT_LT((rot.head<3>() - 0.4 * axis).norm(), 1e-12);
  // Pure translation: upsilon is the translation.
  const auto tr =
      Sim3Log(geometry::Sim3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, -2, 3), 1.0));
  EXPECT_LT((tr.segment<3>(3) - Eigen::Vector3d(1, -2, 3)).norm(), 1e-12);
}

// World-to-camera similarity of a camera at `position` looking along the circle's tangent.
geometry::Sim3 CameraOnCircle(double angle, double radius) {
  const Eigen::Vector3d c(radius * std::cos(angle), 0, radius * std::sin(angle));
  const Eigen::Matrix3d R_wc =
      Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const geometry::SE3 T_wc(R_wc, c);
  return geometry::Sim3(T_wc.inverse());
}

double PositionRmse(const PoseGraph& graph, const std::vector<geometry::Sim3>& truth) {
  double sum = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    sum +=
        (graph.nodes[i].inverse().translation() - truth[i].inverse().translation()).squaredNorm();
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

// The drifting loop of the next tests: 80 cameras around a 50 m circle, odometry whose scale
// shrinks 1% a step and turns 0.1 degree too far, and one true loop edge.
PoseGraph DriftingCircle(std::vector<geometry::Sim3>* truth_out) {
  const int n = 80;
  std::vector<geometry::Sim3>& truth = *truth_out;
  for (int i = 0; i < n; ++i) truth.push_back(CameraOnCircle(2 * kPi * i / n, 50));
  const geometry::Sim3 drift_step(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * kPi / 180, Eigen::Vector3d::UnitY())),
      Eigen::Vector3d::Zero(), 0.99);
  PoseGraph graph;
  graph.nodes.push_back(truth[0]);
  for (int i = 1; i < n; ++i) {
    const geometry::Sim3 measured = drift_step * truth[i] * truth[i - 1].inverse();
    graph.nodes.push_back(measured * graph.nodes.back());
    graph.edges.push_back({static_cast<std::size_t>(i - 1), static_cast<std::size_t>(i), measured});
  }
  graph.fixed.assign(n, false);
  graph.fixed[0] = true;
  graph.edges.push_back({static_cast<std::size_t>(n - 1), 0, truth[0] * truth[n - 1].inverse()});
  return graph;
}

TEST(PoseGraph, SparseLibrariesAgree) {
  // CHOLMOD and Eigen's factorisation solve the same normal equations: same optimum.
  std::vector<geometry::Sim3> truth;
  PoseGraph eigen = DriftingCircle(&truth);
  PoseGraph cholmod = eigen;
  PoseGraphSettings settings;
  PoseGraphReport report;
  settings.library = SparseLibrary::kEigen;
  const double eigen_cost = OptimizePoseGraph(eigen, settings, &report);
  EXPECT_EQ(report.library, "EIGEN_SPARSE");
  EXPECT_GT(report.iterations, 0);
  settings.library = SparseLibrary::kSuiteSparse;
  const double cholmod_cost = OptimizePoseGraph(cholmod, settings, &report);
  EXPECT_NEAR(cholmod_cost, eigen_cost, 1e-6 * (1 + eigen_cost));
  EXPECT_LT(PositionRmse(cholmod, truth) - PositionRmse(eigen, truth), 1e-6);
}

TEST(PoseGraph, AnalyticAndAutoDiffJacobiansReachTheSameOptimum) {
  // Same residual, Jacobians equal to rounding (sim3_edge_cost_test): the same LM steps.
  std::vector<geometry::Sim3> truth;
  PoseGraph analytic = DriftingCircle(&truth);
  PoseGraph autodiff = analytic;
  PoseGraphSettings settings;
  settings.jacobians = EdgeJacobians::kAnalytic;
  const double analytic_cost = OptimizePoseGraph(analytic, settings);
  settings.jacobians = EdgeJacobians::kAutoDiff;
  const double autodiff_cost = OptimizePoseGraph(autodiff, settings);
  EXPECT_NEAR(analytic_cost, autodiff_cost, 1e-9 * (1 + autodiff_cost));
  for (std::size_t k = 0; k < truth.size(); ++k)
    EXPECT_LT(
        (analytic.nodes[k].inverse().translation() - autodiff.nodes[k].inverse().translation())
            .norm(),
        1e-6);
}

TEST(PoseGraph, ClosesASyntheticDriftingLoop) {
  // 80 cameras around a 50 m circle. Odometry shrinks its scale by 1% a step and turns 0.1
  // degree too far (monocular scale drift); the loop edge from the last camera to the first
  // carries the true relative similarity, as a verified loop does.
  std::vector<geometry::Sim3> truth;
  PoseGraph graph = DriftingCircle(&truth);

  const double before = PositionRmse(graph, truth);
  const double cost_before = PoseGraphCost(graph);
  const double cost_after = OptimizePoseGraph(graph);
  const double after = PositionRmse(graph, truth);
  std::printf("drifting loop: position RMSE %.3f m -> %.3f m (factor %.1f), cost %.4g -> %.4g\n",
              before, after, before / after, cost_before, cost_after);
  EXPECT_GT(before, 5.0);
  // The correction removes at least 80% of the error (the drift spreads evenly over the loop).
  EXPECT_LT(after, before / 5);
  EXPECT_LT(cost_after, 0.01 * cost_before);
}

TEST(PoseGraph, LoopClosingDefaultsStopEarlyAtTheSameCorrection) {
  // The loop closing's solver (a near Gauss-Newton first step, stopping once an iteration gains
  // less than 1e-4 of the cost, CHOLMOD) against Ceres' defaults run to convergence (tolerance
  // 1e-12, 100 iterations): the same drift-corrected trajectory in fewer iterations.
  std::vector<geometry::Sim3> truth;
  PoseGraph converged = DriftingCircle(&truth);
  PoseGraph fast = converged;
  PoseGraphSettings reference;
  reference.iterations = 100;
  reference.function_tolerance = 1e-12;
  PoseGraphReport reference_report;
  const double converged_cost = OptimizePoseGraph(converged, reference, &reference_report);

  const LoopClosingSettings loop;
  const PoseGraphSettings settings = loop.essential_solver;
  PoseGraphReport report;
  const double fast_cost = OptimizePoseGraph(fast, settings, &report);
  std::printf(
      "defaults: %d iterations, cost %.6g, RMSE %.4f m; converged: %d iterations, cost %.6g, RMSE "
      "%.4f m\n",
      report.iterations, fast_cost, PositionRmse(fast, truth), reference_report.iterations,
      converged_cost, PositionRmse(converged, truth));
  EXPECT_LT(report.iterations, reference_report.iterations);
  // Within 1% of the converged cost and 1 cm of its trajectory on a 50 m circle whose drift
  // was metres (ClosesASyntheticDriftingLoop).
  EXPECT_LT(fast_cost, 1.01 * converged_cost + 1e-9);
  double sum = 0;
  for (std::size_t k = 0; k < truth.size(); ++k)
    sum += (fast.nodes[k].inverse().translation() - converged.nodes[k].inverse().translation())
               .squaredNorm();
  EXPECT_LT(std::sqrt(sum / static_cast<double>(truth.size())), 0.01);
}

TEST(PoseGraph, DoglegReachesTheSameOptimum) {
  std::vector<geometry::Sim3> truth;
  PoseGraph lm = DriftingCircle(&truth);
  PoseGraph dogleg = lm;
  PoseGraphSettings settings;
  const double lm_cost = OptimizePoseGraph(lm, settings);
  settings.strategy = TrustRegion::kDogleg;
  const double dogleg_cost = OptimizePoseGraph(dogleg, settings);
  EXPECT_NEAR(dogleg_cost, lm_cost, 0.01 * lm_cost + 1e-9);
  EXPECT_NEAR(PositionRmse(dogleg, truth), PositionRmse(lm, truth), 0.01);
}

}  // namespace
}  // namespace hgi::slam
