// One saliency pass (letterbox, forward, crop, resize, normalise) of the attention-centre model:
// the original 640x480 against its resized copies for the image's aspect (HGI.Saliency.width,
// tools/make_saliency_models.sh), at 1 and 2 OpenCV threads. Arguments: image (0 KITTI
// 1241x376, 1 half-resolution render 620x188, 2 EuRoC 752x480), HGI.Saliency.width (0: the
// original), threads. A width whose copy is absent reports an error instead of a figure.
//   HGI_DATA=../shared/data HGI_MODELS=../shared/models build/bench/saliency_size_bench

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>

#include <opencv2/core.hpp>

#include "bench_data.h"
#include "hgi/feature/hgi_features.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/feature/saliency_model.h"

namespace hgi::bench {
namespace {

// The KITTI render size: half of KITTI 00's 1241x376.
const cv::Size kRenderSize(620, 188);

cv::Mat Image(int which) {
  if (which == 2) return EurocImage(1);
  return BenchImage("kitti_frames/kitti06-13.png", which == 0 ? kKittiSize : kRenderSize);
}

const char* ImageLabel(int which) {
  return which == 0 ? "kitti 1241x376" : which == 1 ? "render 620x188" : "euroc 752x480";
}

void BM_SaliencyPass(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const int width = static_cast<int>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const auto original = SharedModel(feature::kSaliencyModelFile);
  if (!original) return state.SkipWithError("no saliency model (set HGI_MODELS)");
  const cv::Mat image = Image(which);
  feature::OnnxSaliencySettings s;
  s.threads = threads;
  feature::AspectSaliencyModel model(std::make_unique<feature::OnnxSaliencyModel>(*original, s),
                                     feature::ResizedSaliencyDirs({*original, false, ""}),
                                     feature::ResizedSaliencySettings{width}, threads);
  model.prepare(image.size());
  if (width > 0 && model.resizedPath().empty())
    return state.SkipWithError("no resized copy (bash tools/make_saliency_models.sh)");
  cv::setNumThreads(threads);
  model.compute(image);  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(model.compute(image));
  state.SetLabel(std::string(ImageLabel(which)) + ", " + model.name());
}

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

// Wall time (minimum and median over repetitions, the median built in: other engineers share the machine) and CPU
// time of the whole process (all OpenCV threads).
void Configure(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->MeasureProcessCPUTime()
      ->Repetitions(5)
      ->ComputeStatistics("min", Min);
  for (int which : {0, 1, 2})
    for (int width : {0, 640, 480, 320})
      for (int threads : {1, 2}) b->Args({which, width, threads});
}

}  // namespace

BENCHMARK(BM_SaliencyPass)->Apply(Configure);

}  // namespace hgi::bench
