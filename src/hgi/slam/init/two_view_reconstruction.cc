#include "hgi/slam/init/two_view_reconstruction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <future>
#include <numeric>
#include <random>
#include <utility>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "hgi/slam/init/triangulation.h"

namespace hgi::slam {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
/// Minimal set size: the eight-point algorithm's (also used for the homography, as ORB-SLAM).
constexpr std::size_t kMinimalSet = 8;
/// Faugeras' decomposition needs distinct singular values (ratio above this).
constexpr double kDistinctSingularValues = 1.00001;
/// Parallax is read at this rank of the sorted per-point parallaxes (ORB-SLAM2: 50th).
constexpr std::size_t kParallaxRank = 50;

struct Correspondences {
  std::vector<Eigen::Vector2d> p1, p2;  ///< matched pixels
  std::vector<std::size_t> index1;      ///< keypoint index in view 1
};

struct ModelScore {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  double score = 0;
  std::vector<bool> inliers;
  int count() const { return static_cast<int>(std::count(inliers.begin(), inliers.end(), true)); }
};

Eigen::Vector2d Apply(const Eigen::Matrix3d& T, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = T * p.homogeneous();
  return q.hnormalized();
}

double ScoreHomography(const Eigen::Matrix3d& H21, const Correspondences& c, double sigma,
                       double chi2, std::vector<bool>* inliers) {
  const Eigen::Matrix3d H12 = H21.inverse();
  const double inv_sigma2 = 1.0 / (sigma * sigma);
  double score = 0;
  inliers->assign(c.p1.size(), false);
  for (std::size_t i = 0; i < c.p1.size(); ++i) {
    const double e1 = (Apply(H12, c.p2[i]) - c.p1[i]).squaredNorm() * inv_sigma2;
    if (e1 > chi2) continue;
    const double e2 = (Apply(H21, c.p1[i]) - c.p2[i]).squaredNorm() * inv_sigma2;
    if (e2 > chi2) continue;
    score += (chi2 - e1) + (chi2 - e2);
    (*inliers)[i] = true;
  }
  return score;
}

double LineDistance2(const Eigen::Vector3d& line, const Eigen::Vector2d& p) {
  const double num = line.x() * p.x() + line.y() * p.y() + line.z();
  return num * num / (line.x() * line.x() + line.y() * line.y());
}

double ScoreFundamental(const Eigen::Matrix3d& F21, const Correspondences& c, double sigma,
                        double chi2, double score_chi2, std::vector<bool>* inliers) {
  const double inv_sigma2 = 1.0 / (sigma * sigma);
  double score = 0;
  inliers->assign(c.p1.size(), false);
  for (std::size_t i = 0; i < c.p1.size(); ++i) {
    const Eigen::Vector3d l2 = F21 * c.p1[i].homogeneous();
    const double e2 = LineDistance2(l2, c.p2[i]) * inv_sigma2;
    if (e2 > chi2) continue;
    const Eigen::Vector3d l1 = F21.transpose() * c.p2[i].homogeneous();
    const double e1 = LineDistance2(l1, c.p1[i]) * inv_sigma2;
    if (e1 > chi2) continue;
    score += (score_chi2 - e1) + (score_chi2 - e2);
    (*inliers)[i] = true;
  }
  return score;
}

struct MotionCheck {
  int good = 0;
  double parallax_deg = 0;
  std::vector<Eigen::Vector3d> points;  ///< per correspondence
  std::vector<bool> triangulated;       ///< per correspondence
};

// Triangulates the inliers with camera 1 at the origin and camera 2 at [R|t]; counts points
// in front of both cameras with small reprojection error (ORB-SLAM's CheckRT).
MotionCheck CheckMotion(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                        const Correspondences& c, const std::vector<bool>& inliers,
                        const Eigen::Matrix3d& K, double reprojection_th2,
                        double max_parallax_cos) {
  MotionCheck out;
  out.points.assign(c.p1.size(), Eigen::Vector3d::Zero());
  out.triangulated.assign(c.p1.size(), false);
  Eigen::Matrix<double, 3, 4> P1 = Eigen::Matrix<double, 3, 4>::Zero();
  P1.leftCols<3>() = K;
  Eigen::Matrix<double, 3, 4> Rt;
  Rt << R, t;
  const Eigen::Matrix<double, 3, 4> P2 = K * Rt;
  const Eigen::Vector3d O2 = -R.transpose() * t;
  std::vector<double> parallax_cos;
  for (std::size_t i = 0; i < c.p1.size(); ++i) {
    if (!inliers[i]) continue;
    const Eigen::Vector3d X = TriangulateLinear(P1, P2, c.p1[i], c.p2[i]);
    if (!X.allFinite()) continue;
    const Eigen::Vector3d n1 = X, n2 = X - O2;
    const double cos_parallax = n1.dot(n2) / (n1.norm() * n2.norm());
    if (X.z() <= 0 && cos_parallax < max_parallax_cos) continue;
    const Eigen::Vector3d X2 = R * X + t;
    if (X2.z() <= 0 && cos_parallax < max_parallax_cos) continue;
    const Eigen::Vector2d x1 = (K * X).hnormalized();
    if ((x1 - c.p1[i]).squaredNorm() > reprojection_th2) continue;
    const Eigen::Vector2d x2 = (K * X2).hnormalized();
    if ((x2 - c.p2[i]).squaredNorm() > reprojection_th2) continue;
    parallax_cos.push_back(cos_parallax);
    out.points[i] = X;
    ++out.good;
    if (cos_parallax < max_parallax_cos) out.triangulated[i] = true;
  }
  if (!parallax_cos.empty()) {
    std::sort(parallax_cos.begin(), parallax_cos.end());
    const std::size_t rank = std::min(kParallaxRank, parallax_cos.size() - 1);
    out.parallax_deg = std::acos(std::clamp(parallax_cos[rank], -1.0, 1.0)) * kRadToDeg;
  }
  return out;
}

}  // namespace

Eigen::Matrix3d ProjectToEssential(const Eigen::Matrix3d& F21, const Eigen::Matrix3d& K) {
  const Eigen::Matrix3d E = K.transpose() * F21 * K;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double s = 0.5 * (svd.singularValues()(0) + svd.singularValues()(1));
  const Eigen::Matrix3d E_essential =
      svd.matrixU() * Eigen::Vector3d(s, s, 0).asDiagonal() * svd.matrixV().transpose();
  const Eigen::Matrix3d K_inv = K.inverse();
  return K_inv.transpose() * E_essential * K_inv;
}

Eigen::Matrix3d NormalizePoints(const std::vector<Eigen::Vector2d>& points,
                                std::vector<Eigen::Vector2d>* normalized) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Vector2d deviation = Eigen::Vector2d::Zero();
  for (const auto& p : points) deviation += (p - mean).cwiseAbs();
  deviation /= static_cast<double>(points.size());
  const double sx = deviation.x() > 0 ? 1.0 / deviation.x() : 1.0;
  const double sy = deviation.y() > 0 ? 1.0 / deviation.y() : 1.0;
  normalized->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    (*normalized)[i] = {(points[i].x() - mean.x()) * sx, (points[i].y() - mean.y()) * sy};
  Eigen::Matrix3d T;
  T << sx, 0, -mean.x() * sx, 0, sy, -mean.y() * sy, 0, 0, 1;
  return T;
}

Eigen::Matrix3d HomographyDlt(const std::vector<Eigen::Vector2d>& p1,
                              const std::vector<Eigen::Vector2d>& p2) {
  const auto n = static_cast<Eigen::Index>(p1.size());
  Eigen::MatrixXd A(2 * n, 9);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double u1 = p1[static_cast<std::size_t>(i)].x(), v1 = p1[static_cast<std::size_t>(i)].y();
    const double u2 = p2[static_cast<std::size_t>(i)].x(), v2 = p2[static_cast<std::size_t>(i)].y();
    A.row(2 * i) << 0, 0, 0, -u1, -v1, -1, v2 * u1, v2 * v1, v2;
    A.row(2 * i + 1) << u1, v1, 1, 0, 0, 0, -u2 * u1, -u2 * v1, -u2;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd h = svd.matrixV().col(8);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  return H;
}

Eigen::Matrix3d FundamentalEightPoint(const std::vector<Eigen::Vector2d>& p1,
                                      const std::vector<Eigen::Vector2d>& p2) {
  const auto n = static_cast<Eigen::Index>(p1.size());
  Eigen::MatrixXd A(std::max<Eigen::Index>(n, 9), 9);
  A.setZero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double u1 = p1[static_cast<std::size_t>(i)].x(), v1 = p1[static_cast<std::size_t>(i)].y();
    const double u2 = p2[static_cast<std::size_t>(i)].x(), v2 = p2[static_cast<std::size_t>(i)].y();
    A.row(i) << u2 * u1, u2 * v1, u2, v2 * u1, v2 * v1, v2, u1, v1, 1;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd f = svd.matrixV().col(8);
  Eigen::Matrix3d F;
  F << f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7), f(8);
  // Closest rank-2 matrix.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd_f(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = svd_f.singularValues();
  s(2) = 0;
  return svd_f.matrixU() * s.asDiagonal() * svd_f.matrixV().transpose();
}

void DecomposeEssential(const Eigen::Matrix3d& E, Eigen::Matrix3d* R1, Eigen::Matrix3d* R2,
                        Eigen::Vector3d* t) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  *t = U.col(2).normalized();
  Eigen::Matrix3d W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  *R1 = U * W * V.transpose();
  if (R1->determinant() < 0) *R1 = -*R1;
  *R2 = U * W.transpose() * V.transpose();
  if (R2->determinant() < 0) *R2 = -*R2;
}

std::vector<HomographyMotion> DecomposeHomography(const Eigen::Matrix3d& H21,
                                                  const Eigen::Matrix3d& K) {
  const Eigen::Matrix3d A = K.inverse() * H21 * K;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  const double s = U.determinant() * V.determinant();
  const double d1 = svd.singularValues()(0), d2 = svd.singularValues()(1),
               d3 = svd.singularValues()(2);
  if (d1 / d2 < kDistinctSingularValues || d2 / d3 < kDistinctSingularValues) return {};
  const double d1s = d1 * d1, d2s = d2 * d2, d3s = d3 * d3;
  const double a1 = std::sqrt((d1s - d2s) / (d1s - d3s));
  const double a3 = std::sqrt((d2s - d3s) / (d1s - d3s));
  const double x1[] = {a1, a1, -a1, -a1};
  const double x3[] = {a3, -a3, a3, -a3};
  std::vector<HomographyMotion> out;

  // d' = d2.
  const double sin_theta_abs = std::sqrt((d1s - d2s) * (d2s - d3s)) / ((d1 + d3) * d2);
  const double cos_theta = (d2s + d1 * d3) / ((d1 + d3) * d2);
  const double sin_theta[] = {sin_theta_abs, -sin_theta_abs, -sin_theta_abs, sin_theta_abs};
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix3d Rp = Eigen::Matrix3d::Identity();
    Rp(0, 0) = cos_theta;
    Rp(0, 2) = -sin_theta[i];
    Rp(2, 0) = sin_theta[i];
    Rp(2, 2) = cos_theta;
    HomographyMotion m;
    m.R = s * U * Rp * V.transpose();
    m.t = (U * Eigen::Vector3d(x1[i], 0, -x3[i]) * (d1 - d3)).normalized();
    m.n = V * Eigen::Vector3d(x1[i], 0, x3[i]);
    if (m.n.z() < 0) m.n = -m.n;
    out.push_back(m);
  }
  // d' = -d2.
  const double sin_phi_abs = std::sqrt((d1s - d2s) * (d2s - d3s)) / ((d1 - d3) * d2);
  const double cos_phi = (d1 * d3 - d2s) / ((d1 - d3) * d2);
  const double sin_phi[] = {sin_phi_abs, -sin_phi_abs, -sin_phi_abs, sin_phi_abs};
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix3d Rp = Eigen::Matrix3d::Identity();
    Rp(0, 0) = cos_phi;
    Rp(0, 2) = sin_phi[i];
    Rp(1, 1) = -1;
    Rp(2, 0) = sin_phi[i];
    Rp(2, 2) = -cos_phi;
    HomographyMotion m;
    m.R = s * U * Rp * V.transpose();
    m.t = (U * Eigen::Vector3d(x1[i], 0, x3[i]) * (d1 + d3)).normalized();
    m.n = V * Eigen::Vector3d(x1[i], 0, x3[i]);
    if (m.n.z() < 0) m.n = -m.n;
    out.push_back(m);
  }
  return out;
}

TwoViewReconstruction::TwoViewReconstruction(const Eigen::Matrix3d& K, InitializerSettings settings)
    : K_(K), settings_(std::move(settings)) {}

TwoViewResult TwoViewReconstruction::reconstruct(const std::vector<cv::KeyPoint>& keypoints1,
                                                 const std::vector<cv::KeyPoint>& keypoints2,
                                                 const std::vector<int>& matches12) const {
  TwoViewResult result;
  result.points.assign(keypoints1.size(), Eigen::Vector3d::Zero());
  result.triangulated.assign(keypoints1.size(), false);

  Correspondences c;
  for (std::size_t i = 0; i < matches12.size(); ++i) {
    if (matches12[i] < 0) continue;
    const cv::Point2f& a = keypoints1[i].pt;
    const cv::Point2f& b = keypoints2[static_cast<std::size_t>(matches12[i])].pt;
    c.p1.emplace_back(a.x, a.y);
    c.p2.emplace_back(b.x, b.y);
    c.index1.push_back(i);
  }
  const std::size_t n = c.p1.size();
  if (n < kMinimalSet) {
    result.reason = "too few matches";
    return result;
  }

  // The same random minimal sets for both models, drawn without replacement.
  std::mt19937 rng(settings_.ransac_seed);
  std::vector<std::array<std::size_t, kMinimalSet>> sets(
      static_cast<std::size_t>(settings_.ransac_iterations));
  std::vector<std::size_t> pool(n);
  for (auto& set : sets) {
    std::iota(pool.begin(), pool.end(), 0);
    for (std::size_t j = 0; j < kMinimalSet; ++j) {
      std::uniform_int_distribution<std::size_t> pick(j, n - 1);
      std::swap(pool[j], pool[pick(rng)]);
      set[j] = pool[j];
    }
  }

  std::vector<Eigen::Vector2d> n1, n2;
  const Eigen::Matrix3d T1 = NormalizePoints(c.p1, &n1);
  const Eigen::Matrix3d T2 = NormalizePoints(c.p2, &n2);
  const Eigen::Matrix3d T2_inv = T2.inverse();
  // The fundamental matrix of normalised points, back in pixels, optionally made the
  // fundamental matrix of a camera motion (InitializerSettings::essential_fundamental).
  const auto fundamental = [&](const std::vector<Eigen::Vector2d>& s1,
                               const std::vector<Eigen::Vector2d>& s2) {
    const Eigen::Matrix3d F21 = T2.transpose() * FundamentalEightPoint(s1, s2) * T1;
    return settings_.essential_fundamental ? ProjectToEssential(F21, K_) : F21;
  };

  // Homography and fundamental matrix RANSAC run in parallel on the same minimal sets.
  const auto find_homography = [&] {
    ModelScore best;
    std::vector<Eigen::Vector2d> s1(kMinimalSet), s2(kMinimalSet);
    std::vector<bool> inliers;
    for (const auto& set : sets) {
      for (std::size_t j = 0; j < kMinimalSet; ++j) {
        s1[j] = n1[set[j]];
        s2[j] = n2[set[j]];
      }
      const Eigen::Matrix3d H21 = T2_inv * HomographyDlt(s1, s2) * T1;
      if (!(std::abs(H21.determinant()) > 0)) continue;
      const double sh =
          ScoreHomography(H21, c, settings_.sigma, settings_.homography_chi2, &inliers);
      if (sh > best.score) best = {H21, sh, inliers};
    }
    return best;
  };
  const auto find_fundamental = [&] {
    ModelScore best;
    std::vector<Eigen::Vector2d> s1(kMinimalSet), s2(kMinimalSet);
    std::vector<bool> inliers;
    for (const auto& set : sets) {
      for (std::size_t j = 0; j < kMinimalSet; ++j) {
        s1[j] = n1[set[j]];
        s2[j] = n2[set[j]];
      }
      const Eigen::Matrix3d F21 = fundamental(s1, s2);
      const double sf = ScoreFundamental(F21, c, settings_.sigma, settings_.fundamental_chi2,
                                         settings_.fundamental_score_chi2, &inliers);
      if (sf > best.score) best = {F21, sf, inliers};
    }
    return best;
  };
  // The best minimal-set model is re-estimated from all its inliers, repeatedly while the
  // score grows (the final least-squares step of Hartley-Zisserman's RANSAC recipe).
  const auto refit = [&](ModelScore model, bool homography) {
    std::vector<bool> inliers;
    for (int round = 0; round < settings_.refit_rounds; ++round) {
      std::vector<Eigen::Vector2d> s1, s2;
      for (std::size_t i = 0; i < n; ++i)
        if (model.inliers[i]) {
          s1.push_back(n1[i]);
          s2.push_back(n2[i]);
        }
      if (s1.size() < kMinimalSet) break;
      const Eigen::Matrix3d M =
          homography ? Eigen::Matrix3d(T2_inv * HomographyDlt(s1, s2) * T1)
                     : fundamental(s1, s2);
      const double score =
          homography ? ScoreHomography(M, c, settings_.sigma, settings_.homography_chi2, &inliers)
                     : ScoreFundamental(M, c, settings_.sigma, settings_.fundamental_chi2,
                                        settings_.fundamental_score_chi2, &inliers);
      if (!(score > model.score)) break;
      model = {M, score, inliers};
    }
    return model;
  };
  auto fundamental_future =
      std::async(std::launch::async, [&] { return refit(find_fundamental(), false); });
  const ModelScore best_h = refit(find_homography(), true);
  const ModelScore best_f = fundamental_future.get();
  const double total = best_h.score + best_f.score;
  result.score_ratio = total > 0 ? static_cast<float>(best_h.score / total) : 0.0f;
  result.homography_inliers = best_h.count();
  result.fundamental_inliers = best_f.count();

  const double th2 = 4.0 * settings_.sigma * settings_.sigma;
  MotionCheck chosen;
  bool ok = false;
  if (result.score_ratio > settings_.homography_score_ratio) {
    result.model = "homography";
    result.inliers = best_h.count();
    const auto motions = DecomposeHomography(best_h.M, K_);
    if (motions.empty()) {
      result.reason = "degenerate homography (pure rotation or no motion)";
      return result;
    }
    int best_good = 0, second_good = 0;
    std::size_t best_index = 0;
    std::vector<MotionCheck> checks;
    for (std::size_t i = 0; i < motions.size(); ++i) {
      checks.push_back(CheckMotion(motions[i].R, motions[i].t, c, best_h.inliers, K_, th2,
                                   settings_.max_parallax_cos));
      const int good = checks.back().good;
      if (good > best_good) {
        second_good = best_good;
        best_good = good;
        best_index = i;
      } else if (good > second_good) {
        second_good = good;
      }
    }
    chosen = std::move(checks[best_index]);
    result.R21 = motions[best_index].R;
    result.t21 = motions[best_index].t;
    result.good_points = best_good;
    result.parallax_deg = static_cast<float>(chosen.parallax_deg);
    if (second_good >= settings_.ambiguous_solution_ratio_h * best_good)
      result.reason = "ambiguous homography motion";
    else if (chosen.parallax_deg < settings_.min_parallax_deg)
      result.reason = "parallax too low";
    else if (best_good <= settings_.min_triangulated ||
             best_good <= settings_.min_good_fraction * result.inliers)
      result.reason = "too few triangulated points";
    else
      ok = true;
  } else {
    result.model = "fundamental";
    result.inliers = best_f.count();
    const Eigen::Matrix3d E21 = K_.transpose() * best_f.M * K_;
    Eigen::Matrix3d R1, R2;
    Eigen::Vector3d t;
    DecomposeEssential(E21, &R1, &R2, &t);
    const std::pair<Eigen::Matrix3d, Eigen::Vector3d> motions[] = {
        {R1, t}, {R2, t}, {R1, -t}, {R2, -t}};
    std::vector<MotionCheck> checks;
    int max_good = 0;
    std::size_t best_index = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      checks.push_back(CheckMotion(motions[i].first, motions[i].second, c, best_f.inliers, K_, th2,
                                   settings_.max_parallax_cos));
      if (checks.back().good > max_good) {
        max_good = checks.back().good;
        best_index = i;
      }
    }
    const int min_good = std::max(static_cast<int>(settings_.min_good_fraction * result.inliers),
                                  settings_.min_triangulated);
    int similar = 0;
    for (const auto& check : checks)
      if (check.good > settings_.ambiguous_solution_ratio_f * max_good) ++similar;
    chosen = std::move(checks[best_index]);
    result.R21 = motions[best_index].first;
    result.t21 = motions[best_index].second;
    result.good_points = max_good;
    result.parallax_deg = static_cast<float>(chosen.parallax_deg);
    if (max_good < min_good)
      result.reason = "too few triangulated points";
    else if (similar > 1)
      result.reason = "ambiguous fundamental motion";
    else if (chosen.parallax_deg <= settings_.min_parallax_deg)
      result.reason = "parallax too low";
    else
      ok = true;
  }
  if (!ok) return result;
  for (std::size_t i = 0; i < n; ++i) {
    if (!chosen.triangulated[i]) continue;
    result.points[c.index1[i]] = chosen.points[i];
    result.triangulated[c.index1[i]] = true;
  }
  result.success = true;
  return result;
}

}  // namespace hgi::slam
