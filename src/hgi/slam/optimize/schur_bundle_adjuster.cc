#include "hgi/slam/optimize/schur_bundle_adjuster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>

namespace hgi::slam {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat63 = Eigen::Matrix<double, 6, 3>;
constexpr int kNoUnknown = -1;

// Ceres' HuberLoss(delta) at s = |r|^2: returns rho(s), sets rho'(s). Its rho'' is never
// positive, so Ceres' corrector reduces to weighting by rho' (iteratively reweighted).
double Huber(double s, double delta, double* weight) {
  if (delta <= 0 || s <= delta * delta) {
    *weight = 1;
    return s;
  }
  const double norm = std::sqrt(s);
  *weight = delta / norm;
  return 2 * delta * norm - delta * delta;
}

struct Linearisation {
  Eigen::Vector2d r;
  Eigen::Matrix<double, 2, 6> J_pose;
  Eigen::Matrix<double, 2, 3> J_point;
  double weight = 1;
};

// The upper block triangle of the reduced camera matrix, written in place into an Eigen
// column-major matrix: block (a, b), a <= b, fills rows 6a..6a+5 of columns 6b..6b+5 (on the
// diagonal only the upper triangle), so the factorisation reads it without a copy.
void ObservationResidual(const BAProblem& p, const BAObservation& o,
                         const std::vector<PoseBlock>& poses, const std::vector<Vec3>& points,
                         Eigen::Vector2d* r, Eigen::Matrix<double, 2, 6>* J_pose,
                         Eigen::Matrix<double, 2, 3>* J_point) {
  const BAIntrinsics& K = p.intrinsics[o.intrinsics];
  ReprojectionResidual(poses[o.pose].data, points[o.point].data(), Eigen::Vector2d(o.u, o.v),
                       o.sqrt_information, K.fx, K.fy, K.cx, K.cy, r, J_pose, J_point);
}

double CostAt(const BAProblem& p, const std::vector<PoseBlock>& poses,
              const std::vector<Vec3>& points, double huber_delta) {
  double cost = 0, weight = 0;
  Eigen::Vector2d r;
  for (const auto& o : p.observations) {
    ObservationResidual(p, o, poses, points, &r, nullptr, nullptr);
    cost += Huber(r.squaredNorm(), huber_delta, &weight);
  }
  return 0.5 * cost;
}

class CameraMatrix {
 public:
  // rows[b]: the sorted cameras a <= b that share a point with camera b, b itself last.
  explicit CameraMatrix(std::vector<std::vector<std::uint32_t>> rows) : rows_(std::move(rows)) {
    const auto n = static_cast<Eigen::Index>(6 * rows_.size());
    std::vector<int> outer(static_cast<std::size_t>(n) + 1, 0);
    for (std::size_t b = 0; b < rows_.size(); ++b)
      for (int j = 0; j < 6; ++j)
        outer[6 * b + static_cast<std::size_t>(j) + 1] =
            static_cast<int>(6 * (rows_[b].size() - 1)) + j + 1;
    for (std::size_t c = 0; c < static_cast<std::size_t>(n); ++c) outer[c + 1] += outer[c];
    S_.resize(n, n);
    S_.resizeNonZeros(outer.back());
    std::copy(outer.begin(), outer.end(), S_.outerIndexPtr());
    for (std::size_t b = 0; b < rows_.size(); ++b) {
      for (int j = 0; j < 6; ++j) {
        int* inner = S_.innerIndexPtr() + outer[6 * b + static_cast<std::size_t>(j)];
        for (std::size_t k = 0; k < rows_[b].size(); ++k) {
          const int rows_here = k + 1 < rows_[b].size() ? 6 : j + 1;
          for (int r = 0; r < rows_here; ++r) *inner++ = static_cast<int>(6 * rows_[b][k]) + r;
        }
      }
    }
  }

  void setZero() { std::fill_n(S_.valuePtr(), S_.nonZeros(), 0.0); }

  // Adds M to block (a, b), a <= b (the upper triangle of M where a == b).
  void add(std::uint32_t a, std::uint32_t b, const Mat6& M) {
    const auto& rows = rows_[b];
    const auto k =
        static_cast<std::size_t>(std::lower_bound(rows.begin(), rows.end(), a) - rows.begin());
    for (int j = 0; j < 6; ++j) {
      double* v = S_.valuePtr() + S_.outerIndexPtr()[6 * b + static_cast<std::uint32_t>(j)] + 6 * k;
      const int last = a == b ? j : 5;
      for (int r = 0; r <= last; ++r) v[r] += M(r, j);
    }
  }

  const Eigen::SparseMatrix<double>& matrix() const { return S_; }

 private:
  std::vector<std::vector<std::uint32_t>> rows_;
  Eigen::SparseMatrix<double> S_;
};

class Solver {
 public:
  Solver(BAProblem& problem, const SchurBAOptions& options) : p_(problem), options_(options) {
    auto& obs = p_.observations;
    std::sort(obs.begin(), obs.end(), [](const BAObservation& a, const BAObservation& b) {
      return a.point != b.point ? a.point < b.point : a.pose < b.pose;
    });
    // Unknown cameras: free poses with at least one observation, numbered in pose order so
    // that observations sorted by pose are sorted by unknown.
    std::vector<bool> observed(p_.poses.size(), false);
    for (const auto& o : obs) observed[o.pose] = true;
    unknown_of_pose_.assign(p_.poses.size(), kNoUnknown);
    int cameras = 0;
    for (std::size_t k = 0; k < p_.poses.size(); ++k)
      if (observed[k] && !(k < p_.fixed.size() && p_.fixed[k])) unknown_of_pose_[k] = cameras++;
    cameras_ = static_cast<std::size_t>(cameras);
    point_begin_.assign(p_.points.size() + 1, 0);
    for (const auto& o : obs) ++point_begin_[o.point + 1];
    for (std::size_t j = 0; j < p_.points.size(); ++j) point_begin_[j + 1] += point_begin_[j];
    BuildCameraMatrix();
    H_cc_.resize(cameras_);
    g_c_.resize(cameras_);
    D_c_.resize(cameras_);
  }

  SchurBASummary run(const std::atomic<bool>* abort) {
    SchurBASummary summary;
    double cost = Cost(p_.poses, p_.points);
    summary.initial_cost = summary.final_cost = cost;
    double radius = options_.initial_radius, decrease_factor = 2;
    std::vector<PoseBlock> candidate_poses;
    std::vector<Vec3> candidate_points;
    for (int it = 0; it < options_.max_iterations; ++it) {
      if (abort && abort->load()) {
        summary.aborted = true;
        break;
      }
      ++summary.iterations;
      const double lambda = 1.0 / radius;
      double model_decrease = 0, step_norm2 = 0;
      const bool solved =
          Step(lambda, &candidate_poses, &candidate_points, &model_decrease, &step_norm2);
      if (solved && std::sqrt(step_norm2) <= options_.parameter_tolerance *
                                                 (ParameterNorm() + options_.parameter_tolerance)) {
        summary.converged = true;
        break;
      }
      const double new_cost = solved ? Cost(candidate_poses, candidate_points)
                                     : std::numeric_limits<double>::infinity();
      const double quality = model_decrease > 0 ? (cost - new_cost) / model_decrease : -1;
      if (solved && std::isfinite(new_cost) && quality > options_.min_relative_decrease) {
        p_.poses.swap(candidate_poses);
        p_.points.swap(candidate_points);
        const double change = cost - new_cost;
        cost = new_cost;
        ++summary.successful_steps;
        radius = std::min(options_.max_radius,
                          radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * quality - 1.0, 3)));
        decrease_factor = 2;
        if (change <= options_.function_tolerance * (cost + change)) {
          summary.converged = true;
          break;
        }
      } else {
        radius /= decrease_factor;
        decrease_factor *= 2;
        if (radius < options_.min_radius) {
          summary.converged = true;
          break;
        }
      }
    }
    summary.final_cost = cost;
    return summary;
  }

  double Cost(const std::vector<PoseBlock>& poses, const std::vector<Vec3>& points) const {
    return CostAt(p_, poses, points, options_.huber_delta);
  }

 private:
  // Which cameras share a point: per camera b, the cameras a <= b seen with it.
  void BuildCameraMatrix() {
    const auto& obs = p_.observations;
    std::vector<std::vector<std::uint32_t>> points_of_camera(cameras_);
    for (const auto& o : obs) {
      const int c = unknown_of_pose_[o.pose];
      if (c != kNoUnknown) {
        auto& list = points_of_camera[static_cast<std::size_t>(c)];
        if (list.empty() || list.back() != o.point) list.push_back(o.point);
      }
    }
    std::vector<std::vector<std::uint32_t>> rows(cameras_);
    std::vector<std::size_t> seen(cameras_, std::numeric_limits<std::size_t>::max());
    for (std::size_t b = 0; b < cameras_; ++b) {
      for (const std::uint32_t j : points_of_camera[b]) {
        for (std::size_t i = point_begin_[j]; i < point_begin_[j + 1]; ++i) {
          const int a = unknown_of_pose_[obs[i].pose];
          if (a == kNoUnknown || static_cast<std::size_t>(a) > b) continue;
          if (seen[static_cast<std::size_t>(a)] == b) continue;
          seen[static_cast<std::size_t>(a)] = b;
          rows[b].push_back(static_cast<std::uint32_t>(a));
        }
      }
      std::vector<std::uint32_t>().swap(points_of_camera[b]);
      if (rows[b].empty() || rows[b].back() != b) rows[b].push_back(static_cast<std::uint32_t>(b));
      std::sort(rows[b].begin(), rows[b].end());
      rows[b].shrink_to_fit();
    }
    S_ = std::make_unique<CameraMatrix>(std::move(rows));
  }

  // Linearises point j's observations; returns its damped 3x3 block, sets its gradient and
  // undamped diagonal.
  Mat3 LinearisePoint(std::size_t j, double lambda, Vec3* g_p, Vec3* D_p) {
    lin_.resize(point_begin_[j + 1] - point_begin_[j]);
    Mat3 H = Mat3::Zero();
    g_p->setZero();
    for (std::size_t i = point_begin_[j]; i < point_begin_[j + 1]; ++i) {
      Linearisation& l = lin_[i - point_begin_[j]];
      ObservationResidual(p_, p_.observations[i], p_.poses, p_.points, &l.r, &l.J_pose, &l.J_point);
      Huber(l.r.squaredNorm(), options_.huber_delta, &l.weight);
      H.noalias() += l.weight * l.J_point.transpose() * l.J_point;
      g_p->noalias() += l.weight * l.J_point.transpose() * l.r;
    }
    *D_p = H.diagonal().cwiseMax(options_.min_lm_diagonal).cwiseMin(options_.max_lm_diagonal);
    H.diagonal() += lambda * *D_p;
    return H;
  }

  // One Levenberg-Marquardt step at damping lambda: the candidate, the model's decrease and
  // the squared step norm. False when the camera matrix cannot be factorised.
  bool Step(double lambda, std::vector<PoseBlock>* poses, std::vector<Vec3>* points,
            double* model_decrease, double* step_norm2) {
    const auto& obs = p_.observations;
    S_->setZero();
    for (std::size_t c = 0; c < cameras_; ++c) {
      H_cc_[c].setZero();
      g_c_[c].setZero();
    }
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(6 * cameras_));
    std::vector<Mat63> W, Y;
    std::vector<int> cam;
    Vec3 g_p, D_p;
    for (std::size_t j = 0; j < p_.points.size(); ++j) {
      const std::size_t begin = point_begin_[j], n = point_begin_[j + 1] - begin;
      if (n == 0) continue;
      const Mat3 A_inv = LinearisePoint(j, lambda, &g_p, &D_p).inverse();
      W.resize(n);
      Y.resize(n);
      cam.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        const Linearisation& l = lin_[i];
        cam[i] = unknown_of_pose_[obs[begin + i].pose];
        if (cam[i] == kNoUnknown) continue;
        const auto c = static_cast<std::size_t>(cam[i]);
        H_cc_[c].noalias() += l.weight * l.J_pose.transpose() * l.J_pose;
        g_c_[c].noalias() += l.weight * l.J_pose.transpose() * l.r;
        W[i].noalias() = l.weight * l.J_pose.transpose() * l.J_point;
        Y[i].noalias() = W[i] * A_inv;
        rhs.segment<6>(static_cast<Eigen::Index>(6 * c)).noalias() += Y[i] * g_p;
      }
      // Eliminate the point: S -= W A^-1 W^T over its pairs of cameras (sorted, a <= b).
      for (std::size_t i = 0; i < n; ++i) {
        if (cam[i] == kNoUnknown) continue;
        for (std::size_t k = i; k < n; ++k) {
          if (cam[k] == kNoUnknown) continue;
          Mat6 block = -Y[i] * W[k].transpose();
          if (k != i && cam[k] == cam[i]) block += block.transpose().eval();
          S_->add(static_cast<std::uint32_t>(cam[i]), static_cast<std::uint32_t>(cam[k]), block);
        }
      }
    }
    for (std::size_t c = 0; c < cameras_; ++c) {
      D_c_[c] =
          H_cc_[c].diagonal().cwiseMax(options_.min_lm_diagonal).cwiseMin(options_.max_lm_diagonal);
      Mat6 block = H_cc_[c];
      block.diagonal() += lambda * D_c_[c];
      S_->add(static_cast<std::uint32_t>(c), static_cast<std::uint32_t>(c), block);
      rhs.segment<6>(static_cast<Eigen::Index>(6 * c)) -= g_c_[c];
    }
    if (!factorised_) {
      ldlt_.analyzePattern(S_->matrix());
      factorised_ = true;
    }
    ldlt_.factorize(S_->matrix());
    if (ldlt_.info() != Eigen::Success) return false;
    const Eigen::VectorXd delta_c = ldlt_.solve(rhs);
    if (ldlt_.info() != Eigen::Success || !delta_c.allFinite()) return false;

    // Back-substitute each point with its Jacobians computed again (nothing was kept).
    double decrease = 0, norm2 = 0;
    *poses = p_.poses;
    *points = p_.points;
    for (std::size_t j = 0; j < p_.points.size(); ++j) {
      const std::size_t begin = point_begin_[j], n = point_begin_[j + 1] - begin;
      if (n == 0) continue;
      const Mat3 A = LinearisePoint(j, lambda, &g_p, &D_p);
      Vec3 q = -g_p;
      for (std::size_t i = 0; i < n; ++i) {
        const int c = unknown_of_pose_[obs[begin + i].pose];
        if (c == kNoUnknown) continue;
        const Linearisation& l = lin_[i];
        q.noalias() -= l.weight * l.J_point.transpose() *
                       (l.J_pose * delta_c.segment<6>(static_cast<Eigen::Index>(6 * c)));
      }
      const Vec3 delta_p = A.ldlt().solve(q);
      decrease += -g_p.dot(delta_p) + lambda * delta_p.dot(D_p.cwiseProduct(delta_p));
      norm2 += delta_p.squaredNorm();
      (*points)[j] += delta_p;
    }
    PoseManifold manifold;
    for (std::size_t k = 0; k < p_.poses.size(); ++k) {
      const int c = unknown_of_pose_[k];
      if (c == kNoUnknown) continue;
      const Vec6 d = delta_c.segment<6>(static_cast<Eigen::Index>(6 * c));
      const auto cu = static_cast<std::size_t>(c);
      decrease += -g_c_[cu].dot(d) + lambda * d.dot(D_c_[cu].cwiseProduct(d));
      norm2 += d.squaredNorm();
      manifold.Plus(p_.poses[k].data, d.data(), (*poses)[k].data);
    }
    *model_decrease = 0.5 * decrease;
    *step_norm2 = norm2;
    return std::isfinite(*model_decrease);
  }

  double ParameterNorm() const {
    double n2 = 0;
    for (std::size_t k = 0; k < p_.poses.size(); ++k)
      if (unknown_of_pose_[k] != kNoUnknown)
        n2 += Eigen::Map<const Eigen::Matrix<double, 7, 1>>(p_.poses[k].data).squaredNorm();
    for (const auto& X : p_.points) n2 += X.squaredNorm();
    return std::sqrt(n2);
  }

  BAProblem& p_;
  SchurBAOptions options_;
  std::vector<int> unknown_of_pose_;
  std::size_t cameras_ = 0;
  std::vector<std::size_t> point_begin_;
  std::unique_ptr<CameraMatrix> S_;
  std::vector<Mat6> H_cc_;
  std::vector<Vec6> g_c_, D_c_;
  std::vector<Linearisation> lin_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper> ldlt_;
  bool factorised_ = false;
};

}  // namespace

SchurBASummary SolveSchurBA(BAProblem& problem, const SchurBAOptions& options,
                            const std::atomic<bool>* abort) {
  if (problem.observations.empty()) return {};
  Solver solver(problem, options);
  return solver.run(abort);
}

double BACost(const BAProblem& problem, double huber_delta) {
  return CostAt(problem, problem.poses, problem.points, huber_delta);
}

}  // namespace hgi::slam
