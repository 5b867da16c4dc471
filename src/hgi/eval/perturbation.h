#pragma once
// Builds a drifting "estimate" from a ground-truth trajectory, as visual odometry would give:
// every relative motion gets noise, its translation a slowly changing scale, and the whole
// result is expressed in another frame. Used to exercise ATE/RPE on realistic input and in
// the figures of docs/EVALUATION.md. Deterministic for a seed on every platform (own normal
// sampler on std::mt19937, whose output the standard fixes).

#include <cstdint>

#include "hgi/geometry/se3.h"
#include "hgi/io/trajectory.h"

namespace hgi::eval {

struct PerturbationOptions {
  std::uint32_t seed = 1;
  double translation_noise = 0.01;     ///< std of each axis, as a fraction of the step length
  double rotation_noise_deg = 0.02;    ///< std of each rotation-vector axis per frame, degrees
  double scale_drift_per_100m = 0.01;  ///< relative scale change per 100 m of ground-truth path
  /// Similarity applied to the whole result (a monocular run's arbitrary frame and scale).
  geometry::Sim3 frame;
};

io::Trajectory PerturbTrajectory(const io::Trajectory& ground_truth,
                                 const PerturbationOptions& options);

}  // namespace hgi::eval
