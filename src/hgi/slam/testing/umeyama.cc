#include "hgi/slam/testing/umeyama.h"

#include <cmath>

#include <Eigen/SVD>

namespace hgi::slam::testing {

geometry::Sim3 UmeyamaAlignment(const std::vector<Eigen::Vector3d>& source,
                                const std::vector<Eigen::Vector3d>& target, bool with_scale) {
  const auto n = static_cast<double>(source.size());
  Eigen::Vector3d mean_s = Eigen::Vector3d::Zero(), mean_t = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) {
    mean_s += source[i];
    mean_t += target[i];
  }
  mean_s /= n;
  mean_t /= n;
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  double variance = 0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    sigma += (target[i] - mean_t) * (source[i] - mean_s).transpose();
    variance += (source[i] - mean_s).squaredNorm();
  }
  sigma /= n;
  variance /= n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
  const Eigen::Matrix3d R = svd.matrixU() * S * svd.matrixV().transpose();
  const double scale =
      with_scale && variance > 0 ? (svd.singularValues().asDiagonal() * S).trace() / variance : 1.0;
  const Eigen::Vector3d t = mean_t - scale * R * mean_s;
  return geometry::Sim3(R, t, scale);
}

double AlignedRmse(const geometry::Sim3& S, const std::vector<Eigen::Vector3d>& source,
                   const std::vector<Eigen::Vector3d>& target) {
  double sum = 0;
  for (std::size_t i = 0; i < source.size(); ++i) sum += (target[i] - S * source[i]).squaredNorm();
  return source.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(source.size()));
}

}  // namespace hgi::slam::testing
