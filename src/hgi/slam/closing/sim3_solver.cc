#include "hgi/slam/closing/sim3_solver.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Eigenvalues>

namespace hgi::slam {

namespace {

constexpr int kMinimalSet = 3;

Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : p) c += x;
  return c / static_cast<double>(p.size());
}

}  // namespace

geometry::Sim3 HornSimilarity(const std::vector<Eigen::Vector3d>& p1,
                              const std::vector<Eigen::Vector3d>& p2) {
  const Eigen::Vector3d c1 = Centroid(p1), c2 = Centroid(p2);
  // M = sum r2 r1^T over the centred points (Horn's S matrix).
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < p1.size(); ++i) M += (p2[i] - c2) * (p1[i] - c1).transpose();
  const double Sxx = M(0, 0), Sxy = M(0, 1), Sxz = M(0, 2), Syx = M(1, 0), Syy = M(1, 1),
               Syz = M(1, 2), Szx = M(2, 0), Szy = M(2, 1), Szz = M(2, 2);
  Eigen::Matrix4d N;
  N << Sxx + Syy + Szz, Syz - Szy, Szx - Sxz, Sxy - Syx,  //
      Syz - Szy, Sxx - Syy - Szz, Sxy + Syx, Szx + Sxz,   //
      Szx - Sxz, Sxy + Syx, -Sxx + Syy - Szz, Syz + Szy,  //
      Sxy - Syx, Szx + Sxz, Syz + Szy, -Sxx - Syy + Szz;
  // The unit quaternion rotating r2 onto r1 is the eigenvector of the largest eigenvalue.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(N);
  const Eigen::Vector4d v = eig.eigenvectors().col(3);
  const Eigen::Quaterniond q(v(0), v(1), v(2), v(3));
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  double num = 0, den = 0;
  for (std::size_t i = 0; i < p1.size(); ++i) {
    num += (p1[i] - c1).dot(R * (p2[i] - c2));
    den += (p2[i] - c2).squaredNorm();
  }
  const double s = den > 0 ? num / den : 1.0;
  return geometry::Sim3(q, c1 - s * (R * c2), s);
}

Sim3Ransac::Sim3Ransac(std::vector<Sim3Match> matches, PinholeProjection camera1,
                       PinholeProjection camera2, Sim3RansacSettings settings, std::uint32_t seed)
    : matches_(std::move(matches)),
      camera1_(camera1),
      camera2_(camera2),
      settings_(settings),
      rng_(seed),
      best_inliers_(matches_.size(), false) {
  const auto n = static_cast<int>(matches_.size());
  if (n < std::max(settings_.min_inliers, kMinimalSet)) return;  // max_iterations_ stays 0
  // Iterations for `probability` of drawing one all-inlier set when min_inliers of n are
  // inliers (ORB-SLAM2's SetRansacParameters).
  const double epsilon = static_cast<double>(settings_.min_inliers) / n;
  const double all_inliers = std::pow(epsilon, kMinimalSet);
  int needed = settings_.max_iterations;
  if (all_inliers < 1.0)
    needed = static_cast<int>(
        std::ceil(std::log(1 - settings_.probability) / std::log(1 - all_inliers)));
  max_iterations_ = std::max(1, std::min(needed, settings_.max_iterations));
}

int Sim3Ransac::countInliers(const geometry::Sim3& S12, std::vector<bool>* inliers) const {
  const geometry::Sim3 S21 = S12.inverse();
  int count = 0;
  inliers->assign(matches_.size(), false);
  for (std::size_t i = 0; i < matches_.size(); ++i) {
    const Sim3Match& m = matches_[i];
    const Eigen::Vector3d in1 = S12 * m.p2, in2 = S21 * m.p1;
    if (in1.z() <= 0 || in2.z() <= 0) continue;
    const double e1 = (camera1_.project(in1) - m.uv1).squaredNorm();
    const double e2 = (camera2_.project(in2) - m.uv2).squaredNorm();
    if (e1 < m.max_error1 && e2 < m.max_error2) {
      (*inliers)[i] = true;
      ++count;
    }
  }
  return count;
}

std::optional<geometry::Sim3> Sim3Ransac::iterate(int iterations) {
  std::vector<std::size_t> indices(matches_.size());
  std::vector<Eigen::Vector3d> set1(kMinimalSet), set2(kMinimalSet);
  std::vector<bool> inliers;
  for (int it = 0; it < iterations && !exhausted(); ++it) {
    ++iterations_done_;
    // Three distinct matches (a partial Fisher-Yates shuffle).
    std::iota(indices.begin(), indices.end(), 0);
    for (int k = 0; k < kMinimalSet; ++k) {
      std::uniform_int_distribution<std::size_t> pick(static_cast<std::size_t>(k),
                                                      indices.size() - 1);
      std::swap(indices[static_cast<std::size_t>(k)], indices[pick(rng_)]);
      set1[static_cast<std::size_t>(k)] = matches_[indices[static_cast<std::size_t>(k)]].p1;
      set2[static_cast<std::size_t>(k)] = matches_[indices[static_cast<std::size_t>(k)]].p2;
    }
    const geometry::Sim3 S12 = HornSimilarity(set1, set2);
    if (!(S12.scale() > 0) || !S12.translation().allFinite()) continue;
    const int count = countInliers(S12, &inliers);
    if (count > best_count_) {
      best_count_ = count;
      best_inliers_ = inliers;
      if (count >= settings_.min_inliers) return S12;
    }
  }
  return std::nullopt;
}

}  // namespace hgi::slam
