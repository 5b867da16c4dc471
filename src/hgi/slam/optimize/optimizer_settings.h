#pragma once
// Robust kernels, thresholds and iteration counts of the optimisers; defaults are ORB-SLAM2's
// (Optimizer::PoseOptimization, LocalBundleAdjustment, GlobalBundleAdjustemnt).

#include "hgi/io/settings.h"

namespace hgi::slam {

struct PoseOptimizerSettings {
  double chi2 = 5.991;  ///< outlier bound on the squared, scale-weighted error (2 dof, 95%)
  int rounds = 4;       ///< optimise-then-reclassify rounds
  int iterations_per_round = 10;
  int robust_rounds = 3;        ///< the Huber kernel is dropped after the third round (it == 2)
  int min_edges = 10;           ///< stop reclassifying below this many inliers
  int min_correspondences = 3;  ///< too few to estimate a pose

  static PoseOptimizerSettings FromSettings(const io::Settings& s);
};

struct BundleAdjustmentSettings {
  double chi2 = 5.991;               ///< Huber threshold and outlier bound (2 dof, 95%)
  int local_iterations_robust = 5;   ///< local BA: first pass with the robust kernel
  int local_iterations_refine = 10;  ///< second pass without outliers and kernel
  int global_iterations = 20;
  /// Ceres runs single-threaded by default: runs are reproducible and the other threads
  /// (tracking, loop detection) keep their cores.
  int threads = 1;
  /// Up to this many free keyframes the reduced camera system is solved densely (local BA);
  /// larger problems use Eigen's sparse Cholesky. Neither starts OpenMP threads of its own.
  int dense_schur_max_keyframes = 60;

  static BundleAdjustmentSettings FromSettings(const io::Settings& s);
};

}  // namespace hgi::slam
