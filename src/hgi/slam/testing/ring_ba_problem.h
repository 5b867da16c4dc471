#pragma once
// A synthetic bundle-adjustment problem for tests and benchmarks: cameras on a ring looking
// along it, each creating points ahead that the next cameras see (a track of up to `track`
// observations, one-pixel noise, a fraction moved up to 60 px: outliers for the Huber kernel),
// poses and points perturbed from the truth. The first camera is fixed (the gauge); the
// observations come shuffled, not grouped by point.

#include <vector>

#include "hgi/geometry/se3.h"
#include "hgi/slam/optimize/schur_bundle_adjuster.h"

namespace hgi::slam::testing {

struct RingBAProblemSettings {
  int cameras = 60;
  int points_per_camera = 30;
  int track = 8;          ///< cameras (from the creating one) that may observe a point
  double outliers = 0.0;  ///< fraction of observations moved
  double pixel_noise = 1.0;
  double radius = 40;       ///< of the ring, metres
  double pose_noise = 0.3;  ///< metres, on each translation component of T_cw
  double point_noise = 0.2;
  unsigned seed = 1;
};

struct RingBAProblem {
  BAProblem problem;
  std::vector<geometry::SE3> truth;  ///< T_cw
  std::vector<Eigen::Vector3d> true_points;
};

RingBAProblem MakeRingBAProblem(const RingBAProblemSettings& settings);

/// Mean camera-centre distance to `reference` once the scale is taken out (the first camera
/// fixes the pose, not the scale, of a monocular problem): centres relative to the first
/// camera's, scaled by least squares.
/// The same problem through Ceres (SPARSE_SCHUR, Eigen; the global BA's solver before the
/// matrix-free one), solved in place; returns Ceres' final cost.
double SolveBAWithCeres(BAProblem& problem, double huber_delta, int iterations);

double ScaledCentreError(const BAProblem& problem, const std::vector<geometry::SE3>& reference);

}  // namespace hgi::slam::testing
