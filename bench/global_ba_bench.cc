// Global bundle adjustment, the matrix-free solver (SolveSchurBA) against Ceres (SPARSE_SCHUR,
// Eigen: the solver before it), on a synthetic ring shaped like a KITTI 00 loop's problem:
// `kf` cameras, 85 points created by each, seen by up to 8 cameras (about 580 observations a
// camera: 3000 cameras give 1.73 million observations, the render's last loops 1.75 million),
// one-pixel noise, the Huber kernel of the BA, 10 iterations. Named arguments: kf (cameras),
// ceres (0 the matrix-free solver, 1 Ceres). Counters: observations, final cost, and the
// process' peak RSS over the RSS before the problem was built, in MB and bytes per observation.
// The peak is the process' high-water mark: run one configuration per process, e.g.
//   build/bench/global_ba_bench --benchmark_filter='kf:3000/ceres:0'
// (docs/SLAM.md "Global BA in 78 bytes an observation").
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>

#include "hgi/slam/testing/ring_ba_problem.h"

namespace {

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // kilobytes on Linux
}

double RssMb() {
  long pages = 0, resident = 0;
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
  std::fclose(f);
  return static_cast<double>(resident) * 4096.0 / (1024.0 * 1024.0);
}

void GlobalBA(benchmark::State& state) {
  hgi::slam::testing::RingBAProblemSettings settings;
  settings.cameras = static_cast<int>(state.range(0));
  settings.points_per_camera = 85;
  settings.track = 8;
  settings.radius = 500;
  const bool ceres = state.range(1) != 0;
  const double delta = std::sqrt(5.991);  // BundleAdjustmentSettings::chi2
  constexpr int kIterations = 10;
  double cost = 0, rss_before = 0;
  std::size_t observations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    rss_before = RssMb();
    auto ring = hgi::slam::testing::MakeRingBAProblem(settings);
    observations = ring.problem.observations.size();
    state.ResumeTiming();
    if (ceres) {
      cost = hgi::slam::testing::SolveBAWithCeres(ring.problem, delta, kIterations);
    } else {
      hgi::slam::SchurBAOptions options;
      options.huber_delta = delta;
      options.max_iterations = kIterations;
      cost = hgi::slam::SolveSchurBA(ring.problem, options).final_cost;
    }
  }
  const double extra = PeakRssMb() - rss_before;
  state.counters["observations"] = static_cast<double>(observations);
  state.counters["final_cost"] = cost;
  state.counters["peak_over_mb"] = extra;
  state.counters["bytes_per_obs"] = extra * 1024.0 * 1024.0 / static_cast<double>(observations);
}

BENCHMARK(GlobalBA)
    ->ArgNames({"kf", "ceres"})
    ->ArgsProduct({{600, 3000}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
