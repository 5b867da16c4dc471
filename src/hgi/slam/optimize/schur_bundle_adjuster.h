#pragma once
// A matrix-free Levenberg-Marquardt bundle adjuster for the global BA of a large map.
//
// Why not Ceres here: Ceres keeps a residual block, a cost object, the Jacobian and its block
// structure for every observation, about 950 bytes each; a KITTI 00 loop has 1.75 million
// observations, so the global BA was the run's memory peak (1.6 GB). This solver keeps only the
// observations (24 bytes each) and the reduced camera matrix: each iteration linearises point by
// point, eliminates the point into the camera matrix at once (Schur complement), factorises
// the camera matrix (Eigen's sparse LDLT, as Ceres' SPARSE_SCHUR with EIGEN_SPARSE does), and
// recomputes each point's Jacobians to back-substitute. The model and the trust-region rule are
// Ceres' Levenberg-Marquardt defaults, the robust kernel its Huber loss, so the two solve the
// same problem to the same minimum (schur_bundle_adjuster_test.cc).

#include <atomic>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hgi/slam/optimize/reprojection_cost.h"

namespace hgi::slam {

struct BAIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

/// One observation, 24 bytes.
struct BAObservation {
  std::uint32_t pose = 0, point = 0, intrinsics = 0;
  float u = 0, v = 0;
  float sqrt_information = 1;
};

struct BAProblem {
  std::vector<PoseBlock> poses;  ///< T_cw, updated in place
  std::vector<bool> fixed;       ///< per pose; poses without observations are fixed as well
  std::vector<Eigen::Vector3d> points;
  std::vector<BAIntrinsics> intrinsics;
  /// Grouped by point (all observations of a point consecutive), any order within a group.
  std::vector<BAObservation> observations;
};

/// Defaults are Ceres' (Solver::Options) so that the solver minimises as Ceres did before.
struct SchurBAOptions {
  int max_iterations = 20;              ///< successful and unsuccessful steps, as Ceres counts them
  double huber_delta = 0;               ///< Huber threshold on the residual norm; 0: no kernel
  double initial_radius = 1e4;          ///< Ceres initial_trust_region_radius
  double max_radius = 1e16;             ///< Ceres max_trust_region_radius
  double min_radius = 1e-32;            ///< Ceres min_trust_region_radius
  double min_relative_decrease = 1e-3;  ///< Ceres min_relative_decrease (step acceptance)
  double function_tolerance = 1e-6;     ///< Ceres function_tolerance
  double parameter_tolerance = 1e-8;    ///< Ceres parameter_tolerance
  double min_lm_diagonal = 1e-6;        ///< Ceres min_lm_diagonal
  double max_lm_diagonal = 1e32;        ///< Ceres max_lm_diagonal
};

struct SchurBASummary {
  double initial_cost = 0, final_cost = 0;  ///< 0.5 * sum of robustified squared residuals
  int iterations = 0, successful_steps = 0;
  bool converged = false;  ///< a tolerance was met (not the iteration limit)
  bool aborted = false;    ///< the abort flag was raised; the problem holds the last accepted x
};

/// Minimises the problem in place. `abort` (may be null) is read once per iteration.
SchurBASummary SolveSchurBA(BAProblem& problem, const SchurBAOptions& options,
                            const std::atomic<bool>* abort = nullptr);

/// 0.5 * sum of robustified squared residuals at the problem's current estimate.
double BACost(const BAProblem& problem, double huber_delta);

}  // namespace hgi::slam
