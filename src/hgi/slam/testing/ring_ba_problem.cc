#include "hgi/slam/testing/ring_ba_problem.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <ceres/ceres.h>

namespace hgi::slam::testing {

namespace {
constexpr double kFocal = 500, kCx = 320, kCy = 120, kWidth = 640, kHeight = 240;
}  // namespace

RingBAProblem MakeRingBAProblem(const RingBAProblemSettings& s) {
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> noise(0, 1);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  RingBAProblem r;
  r.problem.intrinsics.push_back({kFocal, kFocal, kCx, kCy});
  for (int i = 0; i < s.cameras; ++i) {
    const double a = 2 * M_PI * i / s.cameras;
    const Eigen::Vector3d centre(s.radius * std::cos(a), 0, s.radius * std::sin(a));
    const Eigen::Matrix3d R_wc = Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY()).toRotationMatrix();
    r.truth.push_back(geometry::SE3(Eigen::Quaterniond(R_wc), centre).inverse());
  }
  for (int i = 0; i < s.cameras; ++i) {
    const geometry::SE3 T_wc = r.truth[static_cast<std::size_t>(i)].inverse();
    for (int k = 0; k < s.points_per_camera; ++k) {
      const Eigen::Vector3d p_c(u(rng) * 8, u(rng) * 3, 8 + (u(rng) + 1) * 16);
      const Eigen::Vector3d X = T_wc * p_c;
      const auto index = static_cast<std::uint32_t>(r.true_points.size());
      int seen = 0;
      for (int j = i; j < i + s.track; ++j) {
        const auto c = static_cast<std::size_t>(j % s.cameras);
        const Eigen::Vector3d q = r.truth[c] * X;
        if (q.z() < 1) continue;
        Eigen::Vector2d px(kFocal * q.x() / q.z() + kCx, kFocal * q.y() / q.z() + kCy);
        if (px.x() < 0 || px.x() > kWidth || px.y() < 0 || px.y() > kHeight) continue;
        px += s.pixel_noise * Eigen::Vector2d(noise(rng), noise(rng));
        if (unit(rng) < s.outliers) px += 60 * Eigen::Vector2d(u(rng), u(rng));
        r.problem.observations.push_back({static_cast<std::uint32_t>(c), index, 0,
                                          static_cast<float>(px.x()), static_cast<float>(px.y()),
                                          1.0f});
        ++seen;
      }
      if (seen < 2) {
        r.problem.observations.resize(r.problem.observations.size() -
                                      static_cast<std::size_t>(seen));
        continue;
      }
      r.true_points.push_back(X);
      r.problem.points.push_back(X + s.point_noise *
                                         Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
  }
  for (std::size_t i = 0; i < r.truth.size(); ++i) {
    r.problem.poses.push_back(PoseBlock::From(r.truth[i]));
    if (i == 0) continue;
    for (int d = 0; d < 3; ++d) r.problem.poses.back().data[d] += s.pose_noise * noise(rng);
  }
  r.problem.fixed.assign(r.truth.size(), false);
  r.problem.fixed[0] = true;
  std::shuffle(r.problem.observations.begin(), r.problem.observations.end(), rng);
  return r;
}

double SolveBAWithCeres(BAProblem& p, double huber_delta, int iterations) {
  PoseManifold manifold;
  ceres::HuberLoss huber(huber_delta);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (const auto& o : p.observations) {
    const BAIntrinsics& K = p.intrinsics[o.intrinsics];
    problem.AddResidualBlock(
        new ReprojectionCost(Eigen::Vector2d(o.u, o.v), o.sqrt_information, K.fx, K.fy, K.cx, K.cy),
        huber_delta > 0 ? &huber : nullptr, p.poses[o.pose].data, p.points[o.point].data());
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

double ScaledCentreError(const BAProblem& p, const std::vector<geometry::SE3>& reference) {
  const auto centre = [](const geometry::SE3& T_cw) { return T_cw.inverse().translation(); };
  std::vector<Eigen::Vector3d> est, ref;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    est.push_back(centre(p.poses[k].toSE3()) - centre(p.poses[0].toSE3()));
    ref.push_back(centre(reference[k]) - centre(reference[0]));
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

}  // namespace hgi::slam::testing
