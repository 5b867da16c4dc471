// Essential-graph optimisation time (OptimizePoseGraph) on a synthetic drifting loop the size of
// the KITTI 00 render's last corrections at main's automatic frame factor: 2600 keyframes, each
// with its spanning edge and strong covisibility edges to 6-18 of the keyframes before it (90%
// of them: a window with gaps), four earlier revisits already closed (links across them that
// agree with the poses) and the new loop: the query's 30 covisible keyframes moved by its
// Sim(3), linked to the start, one loop edge. 32k edges, 12 a keyframe, as the runs logged
// (30,735 at 2620 keyframes). Nodes drift as monocular SLAM does (scale 0.77 and 5 degrees of
// heading over the loop); every edge but the loop's is measured on the poses before the
// correction (as the essential graph's are), so the correction's seam carries the
// inconsistency: initial cost 1.1e4, in the range of the render's corrections (1.5 to 5.9e3).
// Named arguments: kf (keyframes), lib (0 SuiteSparse, 1 Eigen), jac (0 analytic, 1 autodiff),
// tol (-log10 of Ceres' function tolerance; 6 is Ceres' default), dog (0 Levenberg-Marquardt,
// 1 dogleg), thr (threads), tr (log10 of the first trust-region radius; 4 is Ceres'
// default, 8 starts near Gauss-Newton). Counters: Ceres' split of the time (wall s), the
// iterations, the final cost, and the camera-centre RMS error (map units) against the truth (ate_m;
// drift_m before the graph) and against the solution at PoseGraphSettings' defaults, Ceres' own
// (vs_default_m: does an early stop reach the same trajectory).
// `build/bench/pose_graph_bench --benchmark_format=csv`: docs/SLAM.md, "Essential graph at
// 2600 keyframes".
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "hgi/slam/closing/pose_graph.h"

namespace {

using hgi::geometry::Sim3;
using hgi::slam::PoseGraph;

constexpr double kPi = 3.14159265358979323846;

// World-to-camera similarity of a camera on a circle, looking along its tangent.
Sim3 CameraOnCircle(double angle, double radius) {
  const Eigen::Vector3d c(radius * std::cos(angle), 0, radius * std::sin(angle));
  const Eigen::Matrix3d R_wc =
      Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return Sim3(hgi::geometry::SE3(R_wc, c).inverse());
}

struct BenchGraph {
  PoseGraph graph;
  std::vector<Sim3> truth;
};

// A stretch of keyframes that revisits an earlier one (KITTI 00's, as fractions of the run).
struct Revisit {
  double from, to;  // where the revisiting and the revisited stretches start
  double length;    // and how long they are
};

BenchGraph DriftingLoop(int n) {
  // A loop of 350 map units: the render's last loop closed a keyframe path of 349 (the
  // monocular map's scale; the real one is 3 km).
  constexpr double kRadius = 56;
  constexpr int kMinWindow = 6, kMaxWindow = 18;  // covisibility reach back, in keyframes
  constexpr double kKeep = 0.9;                   // share of the window with weight >= 100
  constexpr int kCorrected = 30;                  // the query's covisible neighbourhood
  constexpr int kAcross = 2;                      // revisit links either side of the match
  // Earlier revisits, closed and optimised before (their links agree with the poses): the
  // KITTI 00 render's loops 1365/115, 2654/1223, 2704/1964 and 2789/404 (keyframes of 3500).
  constexpr Revisit kEarlier[] = {
      {0.39, 0.03, 0.02}, {0.76, 0.35, 0.015}, {0.77, 0.56, 0.02}, {0.80, 0.115, 0.035}};
  const int matched = kCorrected;  // the start keyframe the query sees again
  const int query = n - 1;
  BenchGraph out;
  std::vector<Sim3>& truth = out.truth;
  // One turn from the matched keyframe to the query: the query stands where it did.
  const int turn = query - matched;
  for (int i = 0; i < n; ++i) truth.push_back(CameraOnCircle(2 * kPi * i / turn, kRadius));
  // Odometry as monocular SLAM drifts: scale shrinks 0.01% and heading errs 0.002 deg a step
  // (a scale of 0.77 at the end; the render's corrections had scales 0.41-1.78).
  const Sim3 drift(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.002 * kPi / 180, Eigen::Vector3d::UnitY())),
      Eigen::Vector3d::Zero(), 0.9999);
  std::vector<Sim3> drifted{truth[0]};
  for (int i = 1; i < n; ++i)
    drifted.push_back(drift * truth[i] * truth[i - 1].inverse() * drifted.back());
  PoseGraph& graph = out.graph;
  graph.nodes = drifted;
  // The correction before the graph: the query takes the pose the loop's Sim(3) gives (the
  // true one, relative to the matched keyframe), its neighbours keep theirs relative to it.
  const Sim3 corrected = truth[query] * truth[matched].inverse() * drifted[matched];
  for (int i = n - kCorrected; i < n; ++i)
    graph.nodes[i] = drifted[i] * drifted[query].inverse() * corrected;
  const auto add = [&](int i, int j, const Sim3& S_ji) {
    graph.edges.push_back({static_cast<std::size_t>(i), static_cast<std::size_t>(j), S_ji});
  };
  const auto before = [&](int i, int j) { return drifted[j] * drifted[i].inverse(); };
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> window(kMinWindow, kMaxWindow);
  std::bernoulli_distribution keep(kKeep);
  for (int j = 1; j < n; ++j) {
    add(j - 1, j, before(j - 1, j));  // spanning tree: the previous keyframe
    const int reach = window(rng);
    for (int i = std::max(0, j - 1 - reach); i < j - 1; ++i)
      if (keep(rng)) add(i, j, before(i, j));
  }
  for (const Revisit& r : kEarlier) {
    const int from = static_cast<int>(r.from * n), to = static_cast<int>(r.to * n);
    const int length = static_cast<int>(r.length * n);
    for (int k = 0; k < length; ++k)
      for (int d = -kAcross; d <= kAcross; ++d)
        if (d == 0 || keep(rng)) add(to + k + d, from + k, before(to + k + d, from + k));
  }
  // The new loop: the neighbourhood sees the start (loop connections, measured on the
  // corrected poses), the query its matched keyframe.
  for (int i = n - kCorrected; i < n; ++i)
    for (int d = -kAcross; d <= kAcross; ++d) {
      const int s = matched - (n - 1 - i) + d;
      if (s < 0) continue;
      if ((i == query && d == 0) || keep(rng)) add(s, i, graph.nodes[i] * graph.nodes[s].inverse());
    }
  graph.fixed.assign(graph.nodes.size(), false);
  graph.fixed[static_cast<std::size_t>(matched)] = true;  // the loop keyframe, as ORB-SLAM2
  return out;
}

double CentreRms(const PoseGraph& graph, const std::vector<Sim3>& reference) {
  double sum = 0;
  for (std::size_t i = 0; i < reference.size(); ++i)
    sum += (graph.nodes[i].inverse().translation() - reference[i].inverse().translation())
               .squaredNorm();
  return std::sqrt(sum / static_cast<double>(reference.size()));
}

// The solution at PoseGraphSettings' defaults (Eigen, Ceres' tolerance and trust region, at
// most 20 iterations): the trajectory an early stop is compared with.
const std::vector<Sim3>& DefaultSolution(int n, const PoseGraph& start) {
  static std::map<int, std::vector<Sim3>> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    PoseGraph graph = start;
    hgi::slam::OptimizePoseGraph(graph);
    it = cache.emplace(n, graph.nodes).first;
  }
  return it->second;
}

void BM_EssentialGraph(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  hgi::slam::PoseGraphSettings settings;
  settings.library = state.range(1) == 0 ? hgi::slam::SparseLibrary::kSuiteSparse
                                         : hgi::slam::SparseLibrary::kEigen;
  settings.jacobians = state.range(2) == 0 ? hgi::slam::EdgeJacobians::kAnalytic
                                           : hgi::slam::EdgeJacobians::kAutoDiff;
  settings.function_tolerance = std::pow(10.0, -static_cast<double>(state.range(3)));
  settings.strategy = state.range(4) == 0 ? hgi::slam::TrustRegion::kLevenbergMarquardt
                                          : hgi::slam::TrustRegion::kDogleg;
  settings.threads = static_cast<int>(state.range(5));
  settings.initial_trust_region_radius = std::pow(10.0, static_cast<double>(state.range(6)));
  const BenchGraph bench = DriftingLoop(n);
  const std::vector<Sim3>& reference = DefaultSolution(n, bench.graph);
  hgi::slam::PoseGraphReport report;
  PoseGraph graph;
  for (auto _ : state) {
    graph = bench.graph;
    benchmark::DoNotOptimize(hgi::slam::OptimizePoseGraph(graph, settings, &report));
  }
  state.counters["edges"] = static_cast<double>(bench.graph.edges.size());
  state.counters["linear_s"] = report.linear_solver_s;
  state.counters["jacobian_s"] = report.jacobian_s;
  state.counters["residual_s"] = report.residual_s;
  state.counters["ceres_s"] = report.total_s;
  state.counters["solver_iterations"] = report.iterations;
  state.counters["rejected"] = report.rejected_steps;
  state.counters["build_cpu_ms"] = report.build_cpu_ms;  // adding the residual blocks
  state.counters["initial_cost"] = report.initial_cost;
  state.counters["final_cost"] = report.final_cost;
  state.counters["ate_m"] = CentreRms(graph, bench.truth);
  state.counters["drift_m"] = CentreRms(bench.graph, bench.truth);
  state.counters["vs_default_m"] = CentreRms(graph, reference);
  state.SetLabel(report.library + (state.range(2) == 0 ? " analytic" : " autodiff") +
                 (state.range(4) == 0 ? " LM" : " dogleg"));
}
BENCHMARK(BM_EssentialGraph)
    ->ArgNames({"kf", "lib", "jac", "tol", "dog", "thr", "tr"})
    ->Args({2600, 1, 0, 6, 0, 1, 4})  // main before: Eigen, Ceres' tolerance and trust region
    ->Args({2600, 0, 0, 6, 0, 1, 4})  // CHOLMOD alone
    ->Args({2600, 0, 0, 4, 0, 1, 4})  // and the tolerance
    ->Args({2600, 1, 0, 4, 0, 1, 8})  // Eigen at the loop closing's defaults
    ->ArgsProduct({{2600}, {0}, {0}, {3, 4, 6}, {0}, {1}, {8}})  // the defaults: tol 4
    ->Args({2600, 0, 0, 4, 0, 2, 8})                             // two Ceres threads
    ->ArgsProduct({{2600}, {0}, {0}, {4, 6}, {1}, {1}, {4}})     // dogleg
    ->Args({2600, 0, 1, 4, 0, 1, 8})                             // autodiff Jacobians
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(2);

}  // namespace
