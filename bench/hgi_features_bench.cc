// Time per HGI feature stage on a KITTI-size (1241x376) and a EuRoC-size (752x480) image at the
// default SuperPoint working width. Real frames and models come from $HGI_DATA / $HGI_MODELS;
// the benchmarks that need a model report an error when it is absent.
//   HGI_DATA=../shared/data HGI_MODELS=../shared/models build/bench/hgi_features_bench

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>

#include "bench_data.h"
#include "hgi/feature/diversity_filter.h"
#include "hgi/feature/hgi_features.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/feature/saliency_model.h"
#include "hgi/feature/salient_descriptor.h"
#include "hgi/feature/salient_keypoints.h"
#include "hgi/feature/superpoint.h"
#include "hgi/feature/triple_merge.h"

namespace hgi::bench {
namespace {

using feature::HgiFeatureSettings;

// Argument 0: KITTI size, 1: EuRoC size. Frame k of a triple of consecutive frames (KITTI 06
// frames 12, 13 and 14; frame 14 is only shared from the colour camera, read as gray).
cv::Mat Frame(int dataset, int k) {
  static const char* kKittiFrames[] = {"kitti06-12.png", "kitti06-13.png", "kitti06-14-color.png"};
  if (dataset == 0) return BenchImage(std::string("kitti_frames/") + kKittiFrames[k], kKittiSize);
  return EurocImage(k);
}

const char* DatasetLabel(int dataset) { return dataset == 0 ? "kitti 1241x376" : "euroc 752x480"; }

feature::SuperPointDnnExtractor* SuperPoint(const HgiFeatureSettings& s = {}) {
  static std::map<int, std::unique_ptr<feature::SuperPointDnnExtractor>> cache;
  auto& slot = cache[s.superpoint.width];
  if (!slot) {
    const auto path = SharedModel(feature::kSuperPointModelFile);
    if (!path) return nullptr;
    slot = std::make_unique<feature::SuperPointDnnExtractor>(*path, s.superpoint);
  }
  return slot.get();
}

feature::OnnxSaliencyModel* Saliency() {
  static std::unique_ptr<feature::OnnxSaliencyModel> model;
  if (!model) {
    const auto path = SharedModel(feature::kSaliencyModelFile);
    if (!path) return nullptr;
    model = std::make_unique<feature::OnnxSaliencyModel>(*path, HgiFeatureSettings{}.onnx_saliency);
  }
  return model.get();
}

void BM_SuperPointInference(benchmark::State& state) {
  auto* sp = SuperPoint();
  if (!sp) return state.SkipWithError("no SuperPoint model (set HGI_MODELS)");
  const cv::Mat image = Frame(static_cast<int>(state.range(0)), 1);
  const cv::Size working = feature::SuperPointWorkingSize(image.size(), sp->settings().width);
  cv::Mat resized;
  cv::resize(image, resized, working, 0, 0, cv::INTER_AREA);
  sp->infer(resized);  // the first forward at a new size allocates the layers
  for (auto _ : state) benchmark::DoNotOptimize(sp->infer(resized));
  state.SetLabel(std::string(DatasetLabel(static_cast<int>(state.range(0)))) + " at " +
                 std::to_string(working.width) + "x" + std::to_string(working.height));
}

void BM_SuperPointPostprocess(benchmark::State& state) {
  auto* sp = SuperPoint();
  if (!sp) return state.SkipWithError("no SuperPoint model (set HGI_MODELS)");
  const cv::Mat image = Frame(static_cast<int>(state.range(0)), 1);
  cv::Mat resized;
  cv::resize(image, resized, feature::SuperPointWorkingSize(image.size(), sp->settings().width), 0,
             0, cv::INTER_AREA);
  const feature::SuperPointTensors tensors = sp->infer(resized);
  std::size_t keypoints = 0;
  for (auto _ : state)
    keypoints = feature::PostprocessSuperPoint(tensors, sp->settings().postprocess).size();
  state.counters["keypoints"] = static_cast<double>(keypoints);
  state.SetLabel(DatasetLabel(static_cast<int>(state.range(0))));
}

void BM_SiftFallback(benchmark::State& state) {
  feature::SiftExtractor sift(HgiFeatureSettings{}.superpoint.postprocess.max_keypoints);
  const cv::Mat image = Frame(static_cast<int>(state.range(0)), 1);
  std::size_t keypoints = 0;
  for (auto _ : state) keypoints = sift.extract(image).size();
  state.counters["keypoints"] = static_cast<double>(keypoints);
  state.SetLabel(DatasetLabel(static_cast<int>(state.range(0))));
}

feature::GeometricFeatures GeometricOf(int dataset, int k) {
  auto* sp = SuperPoint();
  if (sp) return sp->extract(Frame(dataset, k));
  return feature::SiftExtractor(HgiFeatureSettings{}.superpoint.postprocess.max_keypoints)
      .extract(Frame(dataset, k));
}

void BM_DiversityFilter(benchmark::State& state) {
  const auto features = GeometricOf(static_cast<int>(state.range(0)), 1);
  feature::DiversitySettings s;
  s.distance =
      state.range(1) ? feature::DiversityDistance::kSquared : feature::DiversityDistance::kPlain;
  feature::DiversityStats stats;
  for (auto _ : state)
    benchmark::DoNotOptimize(feature::DiversityFilterIndices(features, s, &stats));
  state.counters["input"] = static_cast<double>(features.size());
  state.counters["tested"] = stats.tested;  // keypoints with more than N neighbours
  state.counters["discarded"] = stats.discarded;
  state.counters["max_neighbours"] = stats.max_neighbours;
  state.SetLabel(std::string(DatasetLabel(static_cast<int>(state.range(0)))) + ", T " +
                 ToString(s.distance));
}

void BM_TripleMerge(benchmark::State& state) {
  const int dataset = static_cast<int>(state.range(0));
  const feature::DiversitySettings s;
  const auto prev = feature::DiversityFilter(GeometricOf(dataset, 0), s);
  const auto raw_centre = GeometricOf(dataset, 1);
  const auto centre = feature::DiversityFilter(raw_centre, s);
  const auto next = feature::DiversityFilter(GeometricOf(dataset, 2), s);
  std::size_t merged = 0;
  for (auto _ : state)
    merged = feature::TripleMerge(prev, centre, next, raw_centre.size()).features.size();
  state.counters["union"] = static_cast<double>(prev.size() + centre.size() + next.size());
  state.counters["merged"] = static_cast<double>(merged);
  state.SetLabel(DatasetLabel(dataset));
}

void BM_SaliencyOnnx(benchmark::State& state) {
  auto* model = Saliency();
  if (!model) return state.SkipWithError("no saliency model (set HGI_MODELS)");
  const cv::Mat image = Frame(static_cast<int>(state.range(0)), 1);
  model->compute(image);
  for (auto _ : state) benchmark::DoNotOptimize(model->compute(image));
  state.SetLabel(DatasetLabel(static_cast<int>(state.range(0))));
}

void BM_SaliencySpectralResidual(benchmark::State& state) {
  feature::SpectralResidualSaliency model;
  const cv::Mat image = Frame(static_cast<int>(state.range(0)), 1);
  for (auto _ : state) benchmark::DoNotOptimize(model.compute(image));
  state.SetLabel(DatasetLabel(static_cast<int>(state.range(0))));
}

cv::Mat HeatmapOf(const cv::Mat& image) {
  if (auto* model = Saliency()) return model->compute(image);
  return feature::SpectralResidualSaliency().compute(image);
}

void BM_SalientKeypoints(benchmark::State& state) {
  const cv::Mat image = Frame(static_cast<int>(state.range(0)), 1);
  const cv::Mat heatmap = HeatmapOf(image);
  const feature::SalientKeypointSettings s;
  std::size_t count = 0;
  for (auto _ : state) count = feature::DetectSalientKeypoints(image, heatmap, s).keypoints.size();
  state.counters["keypoints"] = static_cast<double>(count);
  state.SetLabel(DatasetLabel(static_cast<int>(state.range(0))));
}

void BM_SalientDescriptors(benchmark::State& state) {
  const cv::Mat image = Frame(static_cast<int>(state.range(0)), 1);
  const auto keypoints = feature::DetectSalientKeypoints(image, HeatmapOf(image), {}).keypoints;
  const feature::SalientDescriptorSettings s;
  int rows = 0;
  for (auto _ : state) rows = feature::ComputeSalientDescriptors(image, keypoints, s).rows;
  state.counters["descriptors"] = rows;
  state.SetLabel(DatasetLabel(static_cast<int>(state.range(0))));
}

// One HGI frame end to end: three geometric frames, filter, merge, salient set.
void BM_HgiFrame(benchmark::State& state) {
  const int dataset = static_cast<int>(state.range(0));
  auto geometric = feature::CreateGeometricExtractor({}, {});
  auto saliency = feature::CreateSaliencyModel({}, {});
  feature::HgiFeatureExtractor extractor({}, std::move(geometric.backend),
                                         std::move(saliency.backend));
  const cv::Mat frames[] = {Frame(dataset, 0), Frame(dataset, 1), Frame(dataset, 2)};
  for (int i = 0; i < 3; ++i)
    extractor.addFrame(static_cast<std::size_t>(i), frames[i]);  // warm-up
  std::size_t index = 3;
  for (auto _ : state)
    for (const cv::Mat& f : frames) benchmark::DoNotOptimize(extractor.addFrame(index++, f));
  state.SetLabel(std::string(DatasetLabel(dataset)) + ", " + geometric.description.substr(0, 14) +
                 " + " + saliency.description.substr(0, 17));
}

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

// Wall time (minimum over repetitions: the least disturbed by other load on the machine) and
// CPU time of the whole process (all OpenCV threads).
void Configure(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->MeasureProcessCPUTime()
      ->Repetitions(3)
      ->ComputeStatistics("min", Min);
}

BENCHMARK(BM_SuperPointInference)->Arg(0)->Arg(1)->Apply(Configure);
BENCHMARK(BM_SuperPointPostprocess)->Arg(0)->Arg(1)->Apply(Configure);
BENCHMARK(BM_SiftFallback)->Arg(0)->Arg(1)->Apply(Configure);
BENCHMARK(BM_DiversityFilter)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Apply(Configure);
BENCHMARK(BM_TripleMerge)->Arg(0)->Arg(1)->Apply(Configure);
BENCHMARK(BM_SaliencyOnnx)->Arg(0)->Arg(1)->Apply(Configure);
BENCHMARK(BM_SaliencySpectralResidual)->Arg(0)->Arg(1)->Apply(Configure);
BENCHMARK(BM_SalientKeypoints)->Arg(0)->Arg(1)->Apply(Configure);
BENCHMARK(BM_SalientDescriptors)->Arg(0)->Arg(1)->Apply(Configure);
BENCHMARK(BM_HgiFrame)->Arg(0)->Arg(1)->Apply(Configure);

}  // namespace
}  // namespace hgi::bench
