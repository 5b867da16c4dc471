#include "hgi/eval/perturbation.h"

#include <cmath>
#include <random>

namespace hgi::eval {

namespace {

// Box-Muller on the raw 32-bit output: the same numbers with every standard library.
class NormalSampler {
 public:
  explicit NormalSampler(std::uint32_t seed) : rng_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(rng_()) + 1.0) / 4294967297.0;  // in (0, 1)
    const double u2 = static_cast<double>(rng_()) / 4294967296.0;          // in [0, 1)
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  Eigen::Vector3d Vector(double sigma) {
    return sigma * Eigen::Vector3d((*this)(), (*this)(), (*this)());
  }

 private:
  std::mt19937 rng_;
};

}  // namespace

io::Trajectory PerturbTrajectory(const io::Trajectory& ground_truth,
                                 const PerturbationOptions& options) {
  io::Trajectory out;
  out.has_timestamps = ground_truth.has_timestamps;
  if (ground_truth.empty()) return out;
  NormalSampler normal(options.seed);
  const double rotation_sigma = options.rotation_noise_deg * M_PI / 180.0;
  geometry::SE3 pose = ground_truth.poses.front().pose;
  double path = 0;
  out.poses.push_back(ground_truth.poses.front());
  for (std::size_t i = 1; i < ground_truth.size(); ++i) {
    const geometry::SE3& a = ground_truth.poses[i - 1].pose;
    const geometry::SE3& b = ground_truth.poses[i].pose;
    const geometry::SE3 step = a.inverse() * b;
    const double length = step.translation().norm();
    path += length;
    const double scale = 1.0 + options.scale_drift_per_100m * path / 100.0;
    const Eigen::Vector3d t =
        scale * step.translation() + normal.Vector(options.translation_noise * length);
    const Eigen::Vector3d phi = normal.Vector(rotation_sigma);
    const Eigen::Quaterniond noise =
        phi.norm() > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(phi.norm(), phi.normalized()))
                       : Eigen::Quaterniond::Identity();
    pose = pose * geometry::SE3(step.rotation() * noise, t);
    out.poses.push_back({ground_truth.poses[i].timestamp, pose});
  }
  for (auto& p : out.poses) p.pose = options.frame.transformPose(p.pose);
  return out;
}

}  // namespace hgi::eval
