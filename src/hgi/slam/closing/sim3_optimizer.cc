#include "hgi/slam/closing/sim3_optimizer.h"

#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

namespace hgi::slam {

namespace {

// Parameters: q (x y z w, Eigen order), t, log s. Residual: sqrt(info) (observed - projection).
struct Sim3ProjectionCost {
  Sim3ProjectionCost(const Eigen::Vector3d& point, const Eigen::Vector2d& observed,
                     double sqrt_information, const PinholeProjection& camera, bool inverse)
      : point_(point),
        observed_(observed),
        sqrt_information_(sqrt_information),
        camera_(camera),
        inverse_(inverse) {}

  template <typename T>
  bool operator()(const T* q_data, const T* t_data, const T* log_s, T* residuals) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_data);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(t_data);
    const T s = ceres::exp(log_s[0]);
    const Eigen::Matrix<T, 3, 1> X = point_.cast<T>();
    // S12 X (p2 into camera 1) or S12^-1 X = R^T (X - t) / s (p1 into camera 2).
    const Eigen::Matrix<T, 3, 1> p = inverse_ ? Eigen::Matrix<T, 3, 1>(q.conjugate() * (X - t) / s)
                                             : Eigen::Matrix<T, 3, 1>(s * (q * X) + t);
    if (p.z() <= T(0)) {
      residuals[0] = residuals[1] = T(1e3);
      return true;
    }
    const T w(sqrt_information_);
    residuals[0] = w * (T(observed_.x()) - (T(camera_.fx) * p.x() / p.z() + T(camera_.cx)));
    residuals[1] = w * (T(observed_.y()) - (T(camera_.fy) * p.y() / p.z() + T(camera_.cy)));
    return true;
  }

  Eigen::Vector3d point_;
  Eigen::Vector2d observed_;
  double sqrt_information_;
  PinholeProjection camera_;
  bool inverse_;
};

struct Sim3Block {
  double q[4], t[3], log_s[1];
  explicit Sim3Block(const geometry::Sim3& S) {
    const Eigen::Quaterniond r = S.rotation();
    q[0] = r.x(), q[1] = r.y(), q[2] = r.z(), q[3] = r.w();
    for (int i = 0; i < 3; ++i) t[i] = S.translation()[i];
    log_s[0] = std::log(S.scale());
  }
  geometry::Sim3 toSim3() const {
    return geometry::Sim3(Eigen::Quaterniond(q[3], q[0], q[1], q[2]),
                          Eigen::Vector3d(t[0], t[1], t[2]), std::exp(log_s[0]));
  }
};

double SquaredError(const Sim3Match& m, const PinholeProjection& camera1,
                    const PinholeProjection& camera2, const geometry::Sim3& S12, bool second) {
  const Eigen::Vector3d p = second ? S12.inverse() * m.p1 : S12 * m.p2;
  if (p.z() <= 0) return 1e12;
  const Eigen::Vector2d uv = second ? camera2.project(p) : camera1.project(p);
  return (uv - (second ? m.uv2 : m.uv1)).squaredNorm() * (second ? m.information2 : m.information1);
}

void Solve(const std::vector<Sim3Match>& matches, const std::vector<bool>& active,
           const PinholeProjection& camera1, const PinholeProjection& camera2, double chi2,
           int iterations, Sim3Block* block) {
  ceres::Problem::Options options;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(options);
  ceres::HuberLoss huber(std::sqrt(chi2));
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (!active[i]) continue;
    const Sim3Match& m = matches[i];
    using Cost = ceres::AutoDiffCostFunction<Sim3ProjectionCost, 2, 4, 3, 1>;
    problem.AddResidualBlock(
        new Cost(new Sim3ProjectionCost(m.p2, m.uv1, std::sqrt(m.information1), camera1, false)),
        &huber, block->q, block->t, block->log_s);
    problem.AddResidualBlock(
        new Cost(new Sim3ProjectionCost(m.p1, m.uv2, std::sqrt(m.information2), camera2, true)),
        &huber, block->q, block->t, block->log_s);
  }
  if (problem.NumResidualBlocks() == 0) return;
  problem.SetManifold(block->q, new ceres::EigenQuaternionManifold);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
}

}  // namespace

int OptimizeSim3(const std::vector<Sim3Match>& matches, const PinholeProjection& camera1,
                 const PinholeProjection& camera2, geometry::Sim3* S12,
                 std::vector<bool>* inliers, const Sim3OptimizationSettings& settings) {
  if (inliers->size() != matches.size()) inliers->assign(matches.size(), true);
  Sim3Block block(*S12);
  int candidates = 0;
  for (bool b : *inliers) candidates += b;
  Solve(matches, *inliers, camera1, camera2, settings.chi2, settings.iterations, &block);
  int bad = 0;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (!(*inliers)[i]) continue;
    const geometry::Sim3 S = block.toSim3();
    if (SquaredError(matches[i], camera1, camera2, S, false) > settings.chi2 ||
        SquaredError(matches[i], camera1, camera2, S, true) > settings.chi2) {
      (*inliers)[i] = false;
      ++bad;
    }
  }
  if (candidates - bad < settings.min_remaining) return 0;
  Solve(matches, *inliers, camera1, camera2, settings.chi2,
        bad > 0 ? settings.refine_iterations : settings.iterations, &block);
  const geometry::Sim3 S = block.toSim3();
  int count = 0;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (!(*inliers)[i]) continue;
    if (SquaredError(matches[i], camera1, camera2, S, false) > settings.chi2 ||
        SquaredError(matches[i], camera1, camera2, S, true) > settings.chi2) {
      (*inliers)[i] = false;
      continue;
    }
    ++count;
  }
  *S12 = S;
  return count;
}

}  // namespace hgi::slam
