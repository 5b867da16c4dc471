#include "hgi/slam/optimize/pose_optimizer.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "hgi/geometry/se3.h"
#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/map_point.h"

namespace hgi::slam {

namespace {

struct Edge {
  std::size_t index;      ///< keypoint
  Eigen::Vector3d point;  ///< world position
  Eigen::Vector2d observed;
  double information;  ///< 1 / sigma^2 of the keypoint's level
};

// Levenberg-Marquardt damping schedule.
constexpr double kInitialLambda = 1e-4;
constexpr double kLambdaUp = 10.0, kLambdaDown = 0.1;
constexpr double kMinStep = 1e-10;
constexpr double kMinDepth = 1e-6;

// Robust (Huber) cost and weight of one squared, information-weighted error.
double HuberCost(double chi2, double delta, bool robust) {
  if (!robust || chi2 <= delta * delta) return chi2;
  return 2 * delta * std::sqrt(chi2) - delta * delta;
}

double HuberWeight(double chi2, double delta, bool robust) {
  if (!robust || chi2 <= delta * delta) return 1.0;
  return delta / std::sqrt(chi2);
}

double Chi2(const geometry::SE3& T, const Edge& e, const CameraGeometry& cam) {
  const Eigen::Vector3d p = T * e.point;
  if (p.z() <= kMinDepth) return 1e12;
  return (e.observed - cam.project(p)).squaredNorm() * e.information;
}

double TotalCost(const geometry::SE3& T, const std::vector<Edge>& edges,
                 const std::vector<bool>& active, const CameraGeometry& cam, double delta,
                 bool robust) {
  double cost = 0;
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (active[i]) cost += HuberCost(Chi2(T, edges[i], cam), delta, robust);
  return cost;
}

geometry::SE3 Optimize(geometry::SE3 T, const std::vector<Edge>& edges,
                       const std::vector<bool>& active, const CameraGeometry& cam, double delta,
                       bool robust, int iterations) {
  double lambda = kInitialLambda;
  double cost = TotalCost(T, edges, active, cam, delta, robust);
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    const Eigen::Matrix3d R = T.rotationMatrix();
    const Eigen::Vector3d t = T.translation();
    for (std::size_t i = 0; i < edges.size(); ++i) {
      if (!active[i]) continue;
      const Edge& e = edges[i];
      const Eigen::Vector3d p = R * e.point + t;
      if (p.z() <= kMinDepth) continue;
      const double iz = 1.0 / p.z(), iz2 = iz * iz;
      const Eigen::Vector2d r =
          e.observed - Eigen::Vector2d(cam.fx * p.x() * iz + cam.cx, cam.fy * p.y() * iz + cam.cy);
      const double chi2 = r.squaredNorm() * e.information;
      const double w = HuberWeight(chi2, delta, robust) * e.information;
      Eigen::Matrix<double, 2, 3> Jp;
      Jp << cam.fx * iz, 0, -cam.fx * p.x() * iz2, 0, cam.fy * iz, -cam.fy * p.y() * iz2;
      // Residual r = observed - project(exp(delta) * T * X): dr/d(rho, phi) = -Jp [I, -[p]x].
      Eigen::Matrix<double, 2, 6> J;
      J.leftCols<3>() = -Jp;
      J.rightCols<3>() = Jp * geometry::Hat(p);
      H.noalias() += w * J.transpose() * J;
      b.noalias() += w * J.transpose() * r;
    }
    bool improved = false;
    for (int attempt = 0; attempt < iterations && !improved; ++attempt) {
      Eigen::Matrix<double, 6, 6> A = H;
      A.diagonal() *= (1.0 + lambda);
      const Eigen::Matrix<double, 6, 1> step = A.ldlt().solve(-b);
      if (!step.allFinite()) return T;
      const geometry::SE3 candidate = geometry::SE3::Exp(step) * T;
      const double new_cost = TotalCost(candidate, edges, active, cam, delta, robust);
      if (new_cost < cost) {
        T = candidate;
        cost = new_cost;
        lambda = std::max(lambda * kLambdaDown, 1e-12);
        improved = true;
        if (step.norm() < kMinStep) return T;
      } else {
        lambda *= kLambdaUp;
      }
    }
    if (!improved) break;
  }
  return T;
}

}  // namespace

int OptimizePose(Frame& frame, const PoseOptimizerSettings& settings) {
  const CameraGeometry& cam = *frame.camera;
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < frame.map_points.size(); ++i) {
    const auto& point = frame.map_points[i];
    if (!point) continue;
    frame.outliers[i] = false;
    const cv::KeyPoint& kp = frame.keypoints[i];
    edges.push_back({i,
                     point->position(),
                     {kp.pt.x, kp.pt.y},
                     cam.inv_level_sigma2[static_cast<std::size_t>(kp.octave)]});
  }
  const int initial = static_cast<int>(edges.size());
  if (initial < settings.min_correspondences) return 0;

  const double delta = std::sqrt(settings.chi2);
  std::vector<bool> active(edges.size(), true);
  geometry::SE3 T = *frame.T_cw;
  int bad = 0;
  for (int round = 0; round < settings.rounds; ++round) {
    const bool robust = round < settings.robust_rounds;
    T = Optimize(T, edges, active, cam, delta, robust, settings.iterations_per_round);
    bad = 0;
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const bool outlier = Chi2(T, edges[i], cam) > settings.chi2;
      active[i] = !outlier;
      frame.outliers[edges[i].index] = outlier;
      if (outlier) ++bad;
    }
    if (initial - bad < settings.min_edges) break;
  }
  frame.T_cw = T;
  return initial - bad;
}

}  // namespace hgi::slam
