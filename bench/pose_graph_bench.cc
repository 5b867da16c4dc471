// Essential-graph optimisation time (OptimizePoseGraph) on a synthetic drifting loop the size
// of the KITTI 00 render's largest correction: about 2200 keyframes, a spanning edge and seven
// covisibility edges per keyframe (about 17k edges, as the run logged), a few loop edges.
// Arguments: keyframes, sparse library (0 SuiteSparse, 1 Eigen), edge Jacobians (0 analytic,
// 1 autodiff, the earlier implementation), log10 of the first trust-region radius (4: Ceres'
// default, PoseGraphSettings). Counters: Ceres' split of the
// time (linear solver, Jacobians, residuals) in seconds.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "hgi/slam/closing/pose_graph.h"

namespace {

using hgi::geometry::Sim3;
using hgi::slam::PoseGraph;

constexpr double kPi = 3.14159265358979323846;

// World-to-camera similarity of a camera on a circle, looking along its tangent.
Sim3 CameraOnCircle(double angle, double radius) {
  const Eigen::Vector3d c(radius * std::cos(angle), 0, radius * std::sin(angle));
  const Eigen::Matrix3d R_wc = Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return Sim3(hgi::geometry::SE3(R_wc, c).inverse());
}

PoseGraph DriftingLoop(int n) {
  constexpr double kRadius = 500;      // a 3 km loop, KITTI 00's length
  constexpr int kCovisible = 7;        // covisibility edges per keyframe
  constexpr int kLoopEdges = 5;        // keyframes at the end matched to the start
  std::vector<Sim3> truth;
  for (int i = 0; i < n; ++i) truth.push_back(CameraOnCircle(2 * kPi * i / n, kRadius));
  // Odometry as monocular SLAM drifts: scale shrinks 0.05% and heading errs 0.01 deg a step.
  const Sim3 drift(Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * kPi / 180, Eigen::Vector3d::UnitY())),
                   Eigen::Vector3d::Zero(), 0.9995);
  PoseGraph graph;
  graph.nodes.push_back(truth[0]);
  for (int i = 1; i < n; ++i) graph.nodes.push_back(drift * truth[i] * truth[i - 1].inverse() * graph.nodes.back());
  auto add = [&](int i, int j, const Sim3& S_ji) {
    graph.edges.push_back({static_cast<std::size_t>(i), static_cast<std::size_t>(j), S_ji});
  };
  // Spanning and covisibility edges carry the drifted estimate's relative motion (as the
  // essential graph's do: measured before the correction).
  for (int j = 1; j < n; ++j)
    for (int i = std::max(0, j - 1 - kCovisible); i < j; ++i) add(i, j, graph.nodes[j] * graph.nodes[i].inverse());
  for (int k = 0; k < kLoopEdges; ++k) add(n - 1 - k, k, truth[k] * truth[n - 1 - k].inverse());
  graph.fixed.assign(graph.nodes.size(), false);
  graph.fixed[0] = true;
  return graph;
}

void BM_EssentialGraph(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  hgi::slam::PoseGraphSettings settings;
  settings.library = state.range(1) == 0 ? hgi::slam::SparseLibrary::kSuiteSparse : hgi::slam::SparseLibrary::kEigen;
  settings.jacobians = state.range(2) == 0 ? hgi::slam::EdgeJacobians::kAnalytic : hgi::slam::EdgeJacobians::kAutoDiff;
  settings.initial_trust_region_radius = std::pow(10.0, static_cast<double>(state.range(3)));
  const PoseGraph start = DriftingLoop(n);
  hgi::slam::PoseGraphReport report;
  for (auto _ : state) {
    PoseGraph graph = start;
    benchmark::DoNotOptimize(hgi::slam::OptimizePoseGraph(graph, settings, &report));
  }
  state.counters["edges"] = static_cast<double>(start.edges.size());
  state.counters["linear_s"] = report.linear_solver_s;
  state.counters["jacobian_s"] = report.jacobian_s;
  state.counters["residual_s"] = report.residual_s;
  state.counters["iterations"] = report.iterations;
  state.counters["build_cpu_ms"] = report.build_cpu_ms;  // adding the residual blocks
  state.counters["solve_cpu_ms"] = report.solve_cpu_ms;
  state.counters["final_cost"] = report.final_cost;
  state.SetLabel(report.library + (state.range(2) == 0 ? " analytic" : " autodiff"));
}
BENCHMARK(BM_EssentialGraph)
    ->ArgsProduct({{1000, 2200}, {0, 1}, {0, 1}, {4}})
    ->Args({2200, 1, 0, 8})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(3);

}  // namespace
