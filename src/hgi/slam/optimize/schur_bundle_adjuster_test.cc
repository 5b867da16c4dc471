#include "hgi/slam/optimize/schur_bundle_adjuster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <ceres/ceres.h>

namespace hgi::slam {
namespace {

constexpr double kFocal = 500, kCx = 320, kCy = 120, kPixelNoise = 1.0;

struct Scene {
  BAProblem problem;
  std::vector<geometry::SE3> truth;  // T_cw
  std::vector<Eigen::Vector3d> true_points;
};

// Cameras on a circle of radius 40 looking outwards, each seeing nearby points of a ring
// of 'walls' from up to `track` consecutive cameras; poses and points perturbed, a fraction of
// the observations moved far (outliers for the Huber kernel).
Scene MakeScene(int cameras, int points_per_camera, int track, double outliers, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 1);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  Scene s;
  s.problem.intrinsics.push_back({kFocal, kFocal, kCx, kCy});
  constexpr double kRadius = 40;
  for (int i = 0; i < cameras; ++i) {
    const double a = 2 * M_PI * i / cameras;
    const Eigen::Vector3d centre(kRadius * std::cos(a), 0, kRadius * std::sin(a));
    // Camera z along the direction of travel (the tangent), x outwards.
    const Eigen::Matrix3d R_wc =
        Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY()).toRotationMatrix();
    s.truth.push_back(geometry::SE3(Eigen::Quaterniond(R_wc), centre).inverse());
  }
  for (int i = 0; i < cameras; ++i) {
    const geometry::SE3 T_wc = s.truth[static_cast<std::size_t>(i)].inverse();
    for (int k = 0; k < points_per_camera; ++k) {
      const Eigen::Vector3d p_c(u(rng) * 8, u(rng) * 3, 8 + (u(rng) + 1) * 16);
      const Eigen::Vector3d X = T_wc * p_c;
      const auto index = static_cast<std::uint32_t>(s.true_points.size());
      int seen = 0;
      for (int j = i; j < i + track; ++j) {
        const auto c = static_cast<std::size_t>(j % cameras);
        const Eigen::Vector3d q = s.truth[c] * X;
        if (q.z() < 1) continue;
        Eigen::Vector2d px(kFocal * q.x() / q.z() + kCx, kFocal * q.y() / q.z() + kCy);
        if (px.x() < 0 || px.x() > 640 || px.y() < 0 || px.y() > 240) continue;
        px += kPixelNoise * Eigen::Vector2d(noise(rng), noise(rng));
        if (unit(rng) < outliers) px += 60 * Eigen::Vector2d(u(rng), u(rng));
        s.problem.observations.push_back({static_cast<std::uint32_t>(c), index, 0,
                                          static_cast<float>(px.x()), static_cast<float>(px.y()),
                                          1.0f});
        ++seen;
      }
      if (seen < 2) {
        s.problem.observations.resize(s.problem.observations.size() -
                                      static_cast<std::size_t>(seen));
        continue;
      }
      s.true_points.push_back(X);
      s.problem.points.push_back(X + 0.2 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
  }
  for (std::size_t i = 0; i < s.truth.size(); ++i) {
    s.problem.poses.push_back(PoseBlock::From(s.truth[i]));
    if (i == 0) continue;
    for (int d = 0; d < 3; ++d) s.problem.poses.back().data[d] += 0.3 * noise(rng);
  }
  s.problem.fixed.assign(s.truth.size(), false);
  s.problem.fixed[0] = true;
  // Observations arrive in camera order, not grouped by point: the solver groups them.
  std::shuffle(s.problem.observations.begin(), s.problem.observations.end(), rng);
  return s;
}

// The same problem through Ceres (the global BA's solver before this one).
double SolveWithCeres(BAProblem& p, double huber_delta, int iterations) {
  PoseManifold manifold;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (const auto& o : p.observations) {
    const BAIntrinsics& K = p.intrinsics[o.intrinsics];
    problem.AddResidualBlock(
        new ReprojectionCost(Eigen::Vector2d(o.u, o.v), o.sqrt_information, K.fx, K.fy, K.cx, K.cy),
        huber_delta > 0 ? new ceres::HuberLoss(huber_delta) : nullptr, p.poses[o.pose].data,
        p.points[o.point].data());
  }
  for (std::size_t k = 0; k < p.poses.size(); ++k) {
    problem.SetManifold(p.poses[k].data, &manifold);
    if (p.fixed[k]) problem.SetParameterBlockConstant(p.poses[k].data);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_SCHUR;
  options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  options.max_num_iterations = iterations;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return summary.final_cost;
}

// Mean camera-centre error once the scale is taken out: monocular BA fixes the first camera
// but not the scale, so the centres are compared relative to the first, scaled by least squares.
double MeanCentreError(const BAProblem& p, const std::vector<geometry::SE3>& truth) {
  const auto centre = [](const geometry::SE3& T_cw) { return T_cw.inverse().translation(); };
  std::vector<Eigen::Vector3d> est, ref;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    est.push_back(centre(p.poses[k].toSE3()) - centre(p.poses[0].toSE3()));
    ref.push_back(centre(truth[k]) - centre(truth[0]));
  }
  double num = 0, den = 0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    num += est[k].dot(ref[k]);
    den += est[k].squaredNorm();
  }
  const double scale = den > 0 ? num / den : 1;
  double sum = 0;
  for (std::size_t k = 0; k < est.size(); ++k) sum += (scale * est[k] - ref[k]).norm();
  return sum / static_cast<double>(est.size());
}

TEST(SchurBundleAdjuster, ReachesCeresMinimumWithOutliersAndHuber) {
  Scene s = MakeScene(120, 30, 10, 0.03, 7);
  const double delta = std::sqrt(5.991);  // the BA's Huber threshold (bundle_adjustment.h)
  BAProblem ceres_problem = s.problem;
  const double before = BACost(s.problem, delta);
  const double initial_error = MeanCentreError(s.problem, s.truth);
  SchurBAOptions options;
  options.huber_delta = delta;
  options.max_iterations = 50;
  const SchurBASummary summary = SolveSchurBA(s.problem, options);
  const double ceres_cost = SolveWithCeres(ceres_problem, delta, 50);
  std::printf("%zu observations: cost %.1f -> %.1f (Ceres %.1f) in %d iterations\n",
              s.problem.observations.size(), before, summary.final_cost, ceres_cost,
              summary.iterations);

  EXPECT_NEAR(summary.initial_cost, before, 1e-9 * before);
  EXPECT_NEAR(summary.final_cost, BACost(s.problem, delta), 1e-9 * before);
  EXPECT_GT(summary.successful_steps, 0);
  // Both reach the same minimum (the cost is dominated by the pixel noise and the outliers).
  EXPECT_LT(summary.final_cost, 0.2 * before);
  EXPECT_NEAR(summary.final_cost, ceres_cost, 1e-3 * ceres_cost);
  // The poses move towards the truth (up to scale; drift around a ring of one-pixel noise
  // remains) and agree with Ceres'.
  EXPECT_LT(MeanCentreError(s.problem, s.truth), 0.6 * initial_error);
  // Up to the scale, which the first camera does not fix and no cost tells apart.
  std::vector<geometry::SE3> ceres_poses;
  for (const auto& pose : ceres_problem.poses) ceres_poses.push_back(pose.toSE3());
  EXPECT_LT(MeanCentreError(s.problem, ceres_poses), 1e-3);  // metres, on a ring of 80 m
}

TEST(SchurBundleAdjuster, FixedPosesStayAndTheAbortFlagStopsBeforeAStep) {
  Scene s = MakeScene(60, 20, 8, 0.0, 11);
  const PoseBlock first = s.problem.poses[0];
  s.problem.fixed[5] = true;
  const PoseBlock fifth = s.problem.poses[5];
  SchurBAOptions options;
  options.max_iterations = 50;
  const SchurBASummary summary = SolveSchurBA(s.problem, options);
  std::printf("cost %.1f -> %.1f in %d iterations, %d successful\n", summary.initial_cost,
              summary.final_cost, summary.iterations, summary.successful_steps);
  EXPECT_TRUE(summary.converged);
  EXPECT_LT(summary.final_cost, 0.01 * summary.initial_cost);
  for (int d = 0; d < 7; ++d) {
    EXPECT_EQ(s.problem.poses[0].data[d], first.data[d]);
    EXPECT_EQ(s.problem.poses[5].data[d], fifth.data[d]);
  }
  // Without a kernel the minimum is the least-squares one: 0.5 * chi2 with 2 dof per
  // observation minus the parameters, near 0.5 * (noise^2) * (2 * observations - unknowns).
  const double dof = 2.0 * static_cast<double>(s.problem.observations.size()) -
                     3.0 * static_cast<double>(s.problem.points.size()) - 6.0 * 58;
  EXPECT_NEAR(summary.final_cost, 0.5 * kPixelNoise * kPixelNoise * dof, 0.15 * 0.5 * dof);

  Scene t = MakeScene(60, 20, 8, 0.0, 12);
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
