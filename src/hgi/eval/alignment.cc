#include "hgi/eval/alignment.h"

#include <algorithm>
#include <limits>

#include <Eigen/SVD>

#include "hgi/util/error.h"

namespace hgi::eval {

AlignmentMode ParseAlignmentMode(const std::string& name) {
  if (name == "none") return AlignmentMode::kNone;
  if (name == "se3") return AlignmentMode::kSe3;
  if (name == "sim3") return AlignmentMode::kSim3;
  if (name == "scale") return AlignmentMode::kScale;
  throw InputError("", "unknown alignment '" + name + "' (expected none, se3, sim3 or scale)");
}

std::string ToString(AlignmentMode mode) {
  switch (mode) {
    case AlignmentMode::kNone:
      return "none";
    case AlignmentMode::kSe3:
      return "se3";
    case AlignmentMode::kSim3:
      return "sim3";
    case AlignmentMode::kScale:
      return "scale";
  }
  return "unknown";
}

geometry::Sim3 Umeyama(const std::vector<Eigen::Vector3d>& src,
                       const std::vector<Eigen::Vector3d>& dst, bool with_scale) {
  if (src.size() != dst.size())
    throw InputError("", "alignment needs as many estimated as reference positions");
  if (src.size() < 2) throw InputError("", "alignment needs at least 2 pose pairs");
  const double n = static_cast<double>(src.size());
  Eigen::Vector3d mean_src = Eigen::Vector3d::Zero(), mean_dst = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) {
    mean_src += src[i];
    mean_dst += dst[i];
  }
  mean_src /= n;
  mean_dst /= n;

  double variance_src = 0;                               // eq. 36
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // eq. 38, dst x src^T
  for (std::size_t i = 0; i < src.size(); ++i) {
    const Eigen::Vector3d a = src[i] - mean_src;
    variance_src += a.squaredNorm();
    covariance += (dst[i] - mean_dst) * a.transpose();
  }
  variance_src /= n;
  covariance /= n;

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  const int rank = static_cast<int>((d.array() > std::numeric_limits<double>::epsilon()).count());
  if (rank < 2)
    throw InputError("", "degenerate positions (all on one point or line): alignment impossible");

  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();  // eq. 43: keep a right-handed rotation
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
  const Eigen::Matrix3d R = svd.matrixU() * S * svd.matrixV().transpose();              // eq. 40
  const double scale = with_scale ? (d.asDiagonal() * S).trace() / variance_src : 1.0;  // eq. 42
  const Eigen::Vector3d t = mean_dst - scale * R * mean_src;                            // eq. 41
  return geometry::Sim3(R, t, scale);
}

geometry::Sim3 ComputeAlignment(const io::Trajectory& reference, const io::Trajectory& estimate,
                                AlignmentMode mode, int n_to_align) {
  if (mode == AlignmentMode::kNone) return geometry::Sim3();
  std::vector<Eigen::Vector3d> src = estimate.positions(), dst = reference.positions();
  if (n_to_align >= 0) {
    const std::size_t n = std::min(src.size(), static_cast<std::size_t>(n_to_align));
    src.resize(n);
    dst.resize(std::min(dst.size(), n));
  }
  const geometry::Sim3 S = Umeyama(src, dst, mode != AlignmentMode::kSe3);
  if (mode == AlignmentMode::kScale)
    return geometry::Sim3(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), S.scale());
  return S;
}

io::Trajectory ApplyAlignment(const geometry::Sim3& S, const io::Trajectory& trajectory) {
  io::Trajectory out = trajectory;
  for (auto& p : out.poses) p.pose = S.transformPose(p.pose);
  return out;
}

}  // namespace hgi::eval
