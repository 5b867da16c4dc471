#pragma once
// Pose-graph optimisation over Sim(3) (ORB-SLAM2's OptimizeEssentialGraph core) with Ceres.
// Nodes are world-to-camera similarities S_iw; an edge (i, j) carries the measured relative
// similarity S_ji = S_jw S_iw^-1 and the residual is the 7-vector log(S_ji S_iw S_jw^-1), as
// g2o's EdgeSim3, with identity information.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hgi/geometry/se3.h"

namespace hgi::slam {

/// The Sim(3) logarithm (omega, upsilon, sigma): rotation vector, translation part through the
/// inverse of the left Jacobian, log of the scale (g2o's Sim3::log order).
Eigen::Matrix<double, 7, 1> Sim3Log(const geometry::Sim3& S);

struct PoseGraphEdge {
  std::size_t i = 0, j = 0;
  geometry::Sim3 S_ji;  ///< measured S_jw S_iw^-1
};

struct PoseGraph {
  std::vector<geometry::Sim3> nodes;  ///< S_iw
  std::vector<bool> fixed;
  std::vector<PoseGraphEdge> edges;
};

/// The sparse Cholesky behind the Levenberg-Marquardt steps: Eigen's simplicial factorisation,
/// or CHOLMOD (SuiteSparse, what g2o's CholmodSolver in ORB-SLAM2 uses). On the 2200-keyframe
/// graph of session 4 they were even; on the 2600-keyframe bench graph of KITTI 00's density
/// CHOLMOD's supernodal factorisation takes two thirds of Eigen's time (bench/pose_graph_bench,
/// docs/SLAM.md "Essential graph at 2600 keyframes"), and the loop closing takes it.
enum class SparseLibrary { kSuiteSparse, kEigen };

/// The edges' Jacobians: closed form (sim3_edge_cost.h) or Ceres' autodiff of the same
/// residual (the reference the analytic ones are tested against, and the benchmark's baseline).
enum class EdgeJacobians { kAnalytic, kAutoDiff };

/// The trust-region strategy: Levenberg-Marquardt (g2o's OptimizationAlgorithmLevenberg in
/// ORB-SLAM2's essential graph) or Powell's dogleg.
enum class TrustRegion { kLevenbergMarquardt, kDogleg };

struct PoseGraphSettings {
  int iterations = 20;  ///< ORB-SLAM2's optimizer.optimize(20)
  /// Threads of the Jacobian evaluation and of the normal equations' products.
  int threads = 1;
  /// Stop when an iteration lowers the cost by less than this share of it; Ceres' default.
  double function_tolerance = 1e-6;
  TrustRegion strategy = TrustRegion::kLevenbergMarquardt;
  SparseLibrary library = SparseLibrary::kEigen;
  EdgeJacobians jacobians = EdgeJacobians::kAnalytic;
  /// Levenberg-Marquardt's first trust region (damping 1 / radius on the scaled diagonal);
  /// Ceres' default. The loop closing starts near Gauss-Newton (LoopClosingSettings).
  double initial_trust_region_radius = 1e4;
};

/// Where the time of one optimisation went (Ceres' summary: wall seconds), for benchmarks and
/// logs; building the problem and solving it in this thread's CPU ms.
struct PoseGraphReport {
  double build_cpu_ms = 0, solve_cpu_ms = 0;
  double total_s = 0, linear_solver_s = 0, jacobian_s = 0, residual_s = 0;
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
  int rejected_steps = 0;  ///< steps that raised the cost (each one still factorised)
  std::string library;  ///< the sparse library used
};

/// Levenberg-Marquardt on every node not fixed; returns the final cost (half the squared norm
/// of every residual). Falls back to Eigen when Ceres lacks SuiteSparse.
double OptimizePoseGraph(PoseGraph& graph, const PoseGraphSettings& settings = {},
                         PoseGraphReport* report = nullptr);
/// Half the squared norm of every edge residual at the current nodes.
double PoseGraphCost(const PoseGraph& graph);

}  // namespace hgi::slam
