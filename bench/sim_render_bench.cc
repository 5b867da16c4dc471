// Render speed of the synthetic city (`hgi_slam sim`): frames per second at half and full
// KITTI resolution, on one and on two threads, with and without PNG encoding. The
// trajectory is KITTI 00 when $HGI_DATA has it (the world of a 3.7 km drive), else the
// built-in loop. Run: ./build/bench/sim_render_bench
//
// Each iteration renders a batch of consecutive frames, split between the threads as the
// sequence writer splits them; the "fps" counter is frames per wall-clock second.

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>

#include "hgi/io/trajectory.h"
#include "hgi/sim/shapes.h"
#include "hgi/sim/simulator.h"
#include "hgi/sim/source.h"

namespace {

constexpr std::size_t kBatch = 40;  // frames per iteration
constexpr int kPngCompression = 1;  // as the sequence writer
constexpr double kKittiFps = 10.0;

hgi::io::Trajectory BenchTrajectory() {
  const char* data = std::getenv("HGI_DATA");
  if (data) {
    const std::filesystem::path poses = std::filesystem::path(data) / "kitti/poses/00.txt";
    if (std::filesystem::exists(poses))
      return hgi::sim::LoadRenderTrajectory(poses.string(), "", hgi::io::TrajectoryFormat::kKitti,
                                            kKittiFps);
  }
  return hgi::sim::MakeShapeTrajectory(hgi::sim::ShapeSettings{});
}

/// One simulator per image scale, built outside the timed loop.
const hgi::sim::Simulator& SimulatorFor(double scale) {
  static std::map<double, std::unique_ptr<hgi::sim::Simulator>> cache;
  auto& slot = cache[scale];
  if (!slot)
    slot = std::make_unique<hgi::sim::Simulator>(
        BenchTrajectory(), hgi::sim::KittiDefaultCamera().scaled(scale), hgi::sim::SimSettings{});
  return *slot;
}

void RenderBatch(benchmark::State& state, bool encode_png) {
  const double scale = static_cast<double>(state.range(0)) / 100.0;
  const auto threads = static_cast<int>(state.range(1));
  const hgi::sim::Simulator& sim = SimulatorFor(scale);
  std::vector<std::unique_ptr<hgi::sim::RenderContext>> contexts;
  for (int t = 0; t < threads; ++t) contexts.push_back(sim.makeContext());
  const std::vector<int> png{cv::IMWRITE_PNG_COMPRESSION, kPngCompression};
  std::size_t first = 0, frames = 0;
  for (auto _ : state) {
    std::atomic<std::size_t> next{first};
    const std::size_t end = first + kBatch;
    const auto work = [&](int t) {
      std::vector<uchar> bytes;
      for (std::size_t i = next++; i < end; i = next++) {
        const cv::Mat img =
            sim.render(i % sim.frameCount(), contexts[static_cast<std::size_t>(t)].get());
        if (encode_png) cv::imencode(".png", img, bytes, png);
        benchmark::DoNotOptimize(img.data);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
    first = end;
    frames += kBatch;
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["width"] = sim.camera().width;
  state.counters["height"] = sim.camera().height;
  state.SetLabel(sim.frameCount() > 1000 ? "KITTI 00" : "built-in loop");
}

void BM_SimRender(benchmark::State& state) { RenderBatch(state, false); }
void BM_SimRenderPng(benchmark::State& state) { RenderBatch(state, true); }

// Args: image scale in percent of KITTI 1241x376, threads.
BENCHMARK(BM_SimRender)
    ->Args({50, 1})
    ->Args({50, 2})
    ->Args({100, 2})
    ->UseRealTime()
    ->MinTime(4.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimRenderPng)
    ->Args({50, 2})
    ->Args({100, 2})
    ->UseRealTime()
    ->MinTime(4.0)
    ->Unit(benchmark::kMillisecond);

}  // namespace
