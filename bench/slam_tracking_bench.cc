// Tracking-thread CPU time per frame of the SLAM system (sequential mode, so local mapping
// runs in the same thread but is timed separately), on a box-world sequence rendered at half
// and full KITTI resolution. Counters: median and mean tracking CPU ms per frame and median ORB
// extraction ms. For the KITTI city renders use `hgi_slam run` (docs/BENCHMARKS.md).
#include <benchmark/benchmark.h>

#include <vector>

#include "hgi/slam/system.h"
#include "hgi/slam/testing/box_world.h"

namespace {

// KITTI 04-12 intrinsics (P0 of calib.txt) scaled to the wanted width.
hgi::geometry::PinholeCamera KittiCamera(int width) {
  constexpr double kFullWidth = 1226, kFullHeight = 370;
  const double s = width / kFullWidth;
  hgi::geometry::PinholeCamera c;
  c.width = width;
  c.height = static_cast<int>(kFullHeight * s + 0.5);
  c.fx = c.fy = 707.0912 * s;
  c.cx = 601.8873 * s;
  c.cy = 183.1104 * s;
  return c;
}

void BM_TrackBoxWorld(benchmark::State& state) {
  const auto camera = KittiCamera(static_cast<int>(state.range(0)));
  constexpr int kFrames = 120;
  constexpr double kStep = 0.5;  // metres per frame: KITTI-like speed at 10 Hz is 1 m
  static const hgi::slam::testing::BoxWorld world;
  std::vector<cv::Mat> images;
  for (const auto& T : hgi::slam::testing::ForwardTrajectory(kFrames, kStep)) images.push_back(world.render(camera, T));
  hgi::TimingSummary track, orb;
  for (auto _ : state) {
    hgi::slam::System system(camera, hgi::slam::SlamSettings{}, hgi::slam::SystemOptions{true});
    for (std::size_t i = 0; i < images.size(); ++i) system.track(images[i], 0.1 * static_cast<double>(i));
    system.shutdown();
    track = system.tracking().trackTiming().summary();
    orb = system.tracking().orbTiming().summary();
  }
  state.counters["track_median_ms"] = track.median_ms;
  state.counters["track_mean_ms"] = track.mean_ms;
  state.counters["orb_median_ms"] = orb.median_ms;
}
BENCHMARK(BM_TrackBoxWorld)->Arg(613)->Arg(1226)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
