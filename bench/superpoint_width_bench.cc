// SuperPoint time and match quality per working width, to choose HGI.SuperPoint.width.
// Time: resize + inference + post-processing of a KITTI-size (1241x376) frame, wall clock
// ("Time", the minimum over repetitions is the least disturbed by other load) and CPU of the
// whole process ("CPU", both dnn threads). Counters: see match_figures.h.
//   HGI_DATA=../shared/data HGI_MODELS=../shared/models build/bench/superpoint_width_bench

#include <benchmark/benchmark.h>

#include <algorithm>

#include "bench_data.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/feature/superpoint.h"
#include "match_figures.h"

namespace hgi::bench {
namespace {

void BM_SuperPointAtWidth(benchmark::State& state) {
  const auto model = SharedModel(feature::kSuperPointModelFile);
  if (!model) return state.SkipWithError("no SuperPoint model (set HGI_MODELS)");
  feature::SuperPointSettings settings;
  settings.width = static_cast<int>(state.range(0));
  feature::SuperPointDnnExtractor sp(*model, settings);
  const cv::Mat image = BenchImage("kitti_frames/kitti06-12.png", kKittiSize);
  sp.extract(image);  // the first forward at a new size allocates the layers
  for (auto _ : state) benchmark::DoNotOptimize(sp.extract(image));
  const cv::Size working = feature::SuperPointWorkingSize(image.size(), settings.width);
  state.SetLabel(std::to_string(working.width) + "x" + std::to_string(working.height));
  AddKittiCounters(state, sp,
                   1226.0 / feature::SuperPointWorkingSize({1226, 370}, settings.width).width);
}

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

BENCHMARK(BM_SuperPointAtWidth)
    ->Arg(320)
    ->Arg(416)
    ->Arg(512)
    ->Arg(640)
    ->Arg(800)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Repetitions(5)
    ->ComputeStatistics("min", Min);

}  // namespace
}  // namespace hgi::bench
