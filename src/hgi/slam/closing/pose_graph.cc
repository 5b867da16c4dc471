#include "hgi/slam/closing/pose_graph.h"

#include <cmath>

#include <ceres/ceres.h>

#include "hgi/slam/closing/sim3_edge_cost.h"
#include "hgi/util/thread_cpu_timer.h"

namespace hgi::slam {

using sim3_edge::NodeBlock;

Eigen::Matrix<double, 7, 1> Sim3Log(const geometry::Sim3& S) {
  Eigen::Matrix<double, 7, 1> out;
  sim3_edge::Sim3LogT<double>(S.rotation(), S.translation(), S.scale(), out.data());
  return out;
}

double PoseGraphCost(const PoseGraph& graph) {
  double cost = 0;
  for (const auto& e : graph.edges)
    cost += 0.5 * Sim3Log(e.S_ji * graph.nodes[e.i] * graph.nodes[e.j].inverse()).squaredNorm();
  return cost;
}

double OptimizePoseGraph(PoseGraph& graph, const PoseGraphSettings& settings,
                         PoseGraphReport* report) {
  const ThreadCpuTimer build_timer;
  std::vector<NodeBlock> blocks;
  blocks.reserve(graph.nodes.size());
  for (const auto& S : graph.nodes) blocks.emplace_back(S);
  ceres::Problem::Options options;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(options);
  sim3_edge::NodeManifold manifold;
  std::vector<bool> used(blocks.size(), false);
  for (const auto& e : graph.edges) {
    if (e.i == e.j) continue;
    ceres::CostFunction* cost =
        settings.jacobians == EdgeJacobians::kAnalytic
            ? static_cast<ceres::CostFunction*>(new sim3_edge::Sim3EdgeCost(e.S_ji))
            : new ceres::AutoDiffCostFunction<sim3_edge::Sim3EdgeResidual, 7, 8, 8>(
                  new sim3_edge::Sim3EdgeResidual(e.S_ji));
    problem.AddResidualBlock(cost, nullptr, blocks[e.i].data, blocks[e.j].data);
    used[e.i] = used[e.j] = true;
  }
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    if (!used[k]) continue;
    problem.SetManifold(blocks[k].data, &manifold);
    if (graph.fixed[k]) problem.SetParameterBlockConstant(blocks[k].data);
  }
  if (problem.NumResidualBlocks() == 0) return 0;
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type =
      settings.library == SparseLibrary::kSuiteSparse &&
              ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
          ? ceres::SUITE_SPARSE
          : ceres::EIGEN_SPARSE;
  solver.max_num_iterations = settings.iterations;
  solver.num_threads = settings.threads;
  solver.logging_type = ceres::SILENT;
  solver.initial_trust_region_radius = settings.initial_trust_region_radius;
  solver.function_tolerance = settings.function_tolerance;
  solver.trust_region_strategy_type = settings.strategy == TrustRegion::kDogleg
                                          ? ceres::DOGLEG
                                          : ceres::LEVENBERG_MARQUARDT;
  const double build_ms = build_timer.elapsedMs();
  const ThreadCpuTimer solve_timer;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (report) {
    report->build_cpu_ms = build_ms;
    report->solve_cpu_ms = solve_timer.elapsedMs();
    report->total_s = summary.total_time_in_seconds;
    report->linear_solver_s = summary.linear_solver_time_in_seconds;
    report->jacobian_s = summary.jacobian_evaluation_time_in_seconds;
    report->residual_s = summary.residual_evaluation_time_in_seconds;
    report->iterations = static_cast<int>(summary.iterations.size());
    report->rejected_steps = summary.num_unsuccessful_steps;
    report->initial_cost = summary.initial_cost;
    report->final_cost = summary.final_cost;
    report->library = ceres::SparseLinearAlgebraLibraryTypeToString(
        solver.sparse_linear_algebra_library_type);
  }
  for (std::size_t k = 0; k < blocks.size(); ++k)
    if (used[k] && !graph.fixed[k]) graph.nodes[k] = blocks[k].toSim3();
  return summary.final_cost;
}

}  // namespace hgi::slam
