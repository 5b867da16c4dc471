#include "hgi/slam/optimize/schur_bundle_adjuster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hgi/slam/testing/ring_ba_problem.h"

namespace hgi::slam {
namespace {

using testing::MakeRingBAProblem;
using testing::RingBAProblemSettings;
using testing::ScaledCentreError;

TEST(SchurBundleAdjuster, ReachesCeresMinimumWithOutliersAndHuber) {
  RingBAProblemSettings settings;
  settings.cameras = 120;
  settings.track = 10;
  settings.outliers = 0.03;
  settings.seed = 7;
  testing::RingBAProblem s = MakeRingBAProblem(settings);
  const double delta = std::sqrt(5.991);  // the BA's Huber threshold (optimizer_settings.h)
  BAProblem ceres_problem = s.problem;
  const double before = BACost(s.problem, delta);
  const double initial_error = ScaledCentreError(s.problem, s.truth);
  SchurBAOptions options;
  options.huber_delta = delta;
  options.max_iterations = 50;
  const SchurBASummary summary = SolveSchurBA(s.problem, options);
  const double ceres_cost = testing::SolveBAWithCeres(ceres_problem, delta, 50);
  std::printf("%zu observations: cost %.1f -> %.1f (Ceres %.1f) in %d iterations\n",
              s.problem.observations.size(), before, summary.final_cost, ceres_cost,
              summary.iterations);

  EXPECT_NEAR(summary.initial_cost, before, 1e-9 * before);
  EXPECT_NEAR(summary.final_cost, BACost(s.problem, delta), 1e-9 * before);
  EXPECT_TRUE(summary.converged);
  // Both reach the same minimum (the cost is dominated by the pixel noise and the outliers).
  EXPECT_LT(summary.final_cost, 0.2 * before);
  EXPECT_NEAR(summary.final_cost, ceres_cost, 1e-3 * ceres_cost);
  // The poses move towards the truth (up to scale; drift around a ring of one-pixel noise
  // remains) and agree with Ceres', up to the scale, which no cost tells apart.
  EXPECT_LT(ScaledCentreError(s.problem, s.truth), 0.6 * initial_error);
  std::vector<geometry::SE3> ceres_poses;
  for (const auto& pose : ceres_problem.poses) ceres_poses.push_back(pose.toSE3());
  EXPECT_LT(ScaledCentreError(s.problem, ceres_poses), 1e-3);  // metres, on a ring of 80 m
}

TEST(SchurBundleAdjuster, FixedPosesStayAndTheAbortFlagStopsBeforeAStep) {
  RingBAProblemSettings settings;
  settings.points_per_camera = 20;
  settings.seed = 11;
  testing::RingBAProblem s = MakeRingBAProblem(settings);
  const PoseBlock first = s.problem.poses[0];
  s.problem.fixed[5] = true;
  const PoseBlock fifth = s.problem.poses[5];
  SchurBAOptions options;
  options.max_iterations = 50;
  const SchurBASummary summary = SolveSchurBA(s.problem, options);
  EXPECT_TRUE(summary.converged);
  for (int d = 0; d < 7; ++d) {
    EXPECT_EQ(s.problem.poses[0].data[d], first.data[d]);
    EXPECT_EQ(s.problem.poses[5].data[d], fifth.data[d]);
  }
  // Without a kernel the minimum is the least-squares one: 0.5 * noise^2 * (degrees of
  // freedom: 2 per observation less 3 per point and 6 per free camera) in expectation.
  const double dof = 2.0 * static_cast<double>(s.problem.observations.size()) -
                     3.0 * static_cast<double>(s.problem.points.size()) -
                     6.0 * (settings.cameras - 2);
  EXPECT_NEAR(summary.final_cost, 0.5 * dof, 0.15 * 0.5 * dof);

  settings.seed = 12;
  testing::RingBAProblem t = MakeRingBAProblem(settings);
  const BAProblem untouched = t.problem;
  const std::atomic<bool> abort{true};
  const SchurBASummary stopped = SolveSchurBA(t.problem, options, &abort);
  EXPECT_TRUE(stopped.aborted);
  EXPECT_EQ(stopped.iterations, 0);
  for (std::size_t k = 0; k < t.problem.poses.size(); ++k)
    for (int d = 0; d < 7; ++d) EXPECT_EQ(t.problem.poses[k].data[d], untouched.poses[k].data[d]);
}

}  // namespace
}  // namespace hgi::slam
