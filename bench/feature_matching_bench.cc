// Match quality of the geometric backends on the shared real images (counters: see
// match_figures.h), SuperPoint at the default working width beside the SIFT fallback. The
// time is one extraction on KITTI 06 frame 12 (1226x370).
//   HGI_DATA=../shared/data HGI_MODELS=../shared/models build/bench/feature_matching_bench

#include <benchmark/benchmark.h>

#include <memory>

#include "bench_data.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/feature/superpoint.h"
#include "match_figures.h"

namespace hgi::bench {
namespace {

void BM_Matching(benchmark::State& state) {
  const bool superpoint = state.range(0) == 0;
  std::unique_ptr<feature::GeometricExtractor> extractor;
  double working_px = 1.0;
  const feature::SuperPointSettings settings;
  if (superpoint) {
    const auto model = SharedModel(feature::kSuperPointModelFile);
    if (!model) return state.SkipWithError("no SuperPoint model (set HGI_MODELS)");
    extractor = std::make_unique<feature::SuperPointDnnExtractor>(*model, settings);
    working_px = 1226.0 / feature::SuperPointWorkingSize({1226, 370}, settings.width).width;
  } else {
    extractor = std::make_unique<feature::SiftExtractor>(settings.postprocess.max_keypoints);
  }
  const cv::Mat image = SharedGray("kitti_frames/kitti06-12.png");
  if (image.empty()) return state.SkipWithError("no KITTI frames (set HGI_DATA)");
  extractor->extract(image);
  for (auto _ : state) benchmark::DoNotOptimize(extractor->extract(image));
  AddKittiCounters(state, *extractor, working_px);
  AddChurchillCounters(state, *extractor);
  state.SetLabel(superpoint ? "superpoint width " + std::to_string(settings.width) : "sift");
}

BENCHMARK(BM_Matching)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace hgi::bench
