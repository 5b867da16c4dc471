// SuperPoint engines compared (issue 10): OpenCV dnn float, libtorch float and libtorch int8
// (oneDNN), per working width and thread count, and the int8 accuracy against float.
//
// Timing: BM_Extract/engine/width/threads is one extraction of a KITTI-size (1241x376) frame
// (resize + inference, then post-processing; counters give each stage in ms per frame, wall);
// BM_HgiTriple/engine/threads is one HGI frame end to end (three SuperPoint extractions with
// the diversity filter, the triple merge and the salient set with the ONNX saliency model).
// Accuracy: BM_Int8Accuracy/set/width runs float and int8 libtorch on every frame of a set
// (0: the real KITTI 06 frames of $HGI_DATA; 1: the images under $HGI_INT8_RENDERS) and
// reports the share of float keypoints with an int8 keypoint at the same working pixel and
// within one working pixel, and the mean cosine of the descriptors sampled at the float
// keypoints.
// "Time" is wall clock, "CPU" the whole process's CPU time (every thread): on a shared machine
// the CPU time of a run pinned to one core is the better estimate of its idle wall time.
//   export HGI_DATA=../shared/data HGI_MODELS=../shared/models HGI_TORCH_MODELS=build/models
//   taskset -c 1 build/bench/superpoint_engine_bench --benchmark_filter='BM_Extract/./.../1/'

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "bench_data.h"
#include "hgi/feature/hgi_features.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/feature/superpoint_torch.h"

namespace hgi::bench {
namespace {

namespace fs = std::filesystem;
using feature::SuperPointEngine;

constexpr SuperPointEngine kEngines[] = {SuperPointEngine::kDnn, SuperPointEngine::kTorch,
                                         SuperPointEngine::kTorchInt8};

std::optional<std::string> TorchModel(bool int8) {
  return FromEnv(feature::kTorchModelsEnvironmentVariable,
                 int8 ? feature::kSuperPointTorchInt8File : feature::kSuperPointTorchFloatFile);
}

// The extractor of an engine, or the reason it cannot run. Threads: cv::setNumThreads for dnn,
// the settings' libtorch thread count for the torch engines.
std::unique_ptr<feature::GeometricExtractor> Extractor(SuperPointEngine engine, int width,
                                                      int threads, std::string* why_not) {
  feature::SuperPointSettings s;
  s.width = width;
  s.threads = threads;
  if (engine == SuperPointEngine::kDnn) {
    const auto path = SharedModel(feature::kSuperPointModelFile);
    if (!path) return *why_not = "no SuperPoint ONNX (set HGI_MODELS)", nullptr;
    cv::setNumThreads(threads);
    return std::make_unique<feature::SuperPointDnnExtractor>(*path, s);
  }
  const bool int8 = engine == SuperPointEngine::kTorchInt8;
  if (std::string why = feature::TorchSuperPointUnavailable(int8); !why.empty())
    return *why_not = why, nullptr;
  const auto path = TorchModel(int8);
  if (!path) return *why_not = "no TorchScript file (set HGI_TORCH_MODELS)", nullptr;
  return std::make_unique<feature::SuperPointTorchExtractor>(*path, int8, s);
}

void BM_Extract(benchmark::State& state) {
  const SuperPointEngine engine = kEngines[state.range(0)];
  const int width = static_cast<int>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  std::string why;
  auto sp = Extractor(engine, width, threads, &why);
  if (!sp) return state.SkipWithError(why.c_str());
  const cv::Mat image = BenchImage("kitti_frames/kitti06-12.png", kKittiSize);
  sp->extract(image);  // the first forward at a new size allocates the layers
  StageTimes times;
  std::size_t keypoints = 0;
  for (auto _ : state) keypoints = sp->extract(image, &times).size();
  const double n = static_cast<double>(state.iterations());
  state.counters["inference_ms"] = times.ms("superpoint_inference") / n;
  state.counters["postprocess_ms"] = times.ms("superpoint_postprocess") / n;
  state.counters["keypoints"] = static_cast<double>(keypoints);
  const cv::Size working = feature::SuperPointWorkingSize(image.size(), width);
  state.SetLabel(ToString(engine) + " " + std::to_string(working.width) + "x" +
                 std::to_string(working.height) + " " + std::to_string(threads) + " thread(s)");
}

void BM_HgiTriple(benchmark::State& state) {
  const SuperPointEngine engine = kEngines[state.range(0)];
  const int threads = static_cast<int>(state.range(1));
  feature::HgiFeatureSettings settings;
  std::string why;
  auto sp = Extractor(engine, settings.superpoint.width, threads, &why);
  if (!sp) return state.SkipWithError(why.c_str());
  const auto saliency_path = SharedModel(feature::kSaliencyModelFile);
  if (!saliency_path) return state.SkipWithError("no saliency model (set HGI_MODELS)");
  feature::HgiFeatureExtractor hgi(
      settings, std::move(sp),
      std::make_unique<feature::OnnxSaliencyModel>(*saliency_path, settings.onnx_saliency));
  static const char* kFrames[] = {"kitti06-12.png", "kitti06-13.png", "kitti06-14-color.png"};
  std::vector<cv::Mat> frames;
  for (const char* f : kFrames) frames.push_back(BenchImage(std::string("kitti_frames/") + f, kKittiSize));
  std::size_t index = 0;
  const auto triple = [&] {
    std::optional<feature::HgiFrame> out;
    for (int k = 0; k < 3; ++k, ++index) out = hgi.addFrame(index, frames[index % 3]);
    return out;
  };
  triple();  // allocation at the first forward
  StageTimes times;
  for (auto _ : state) {
    auto frame = triple();
    if (frame) times.merge(frame->times);
  }
  const double n = static_cast<double>(state.iterations());
  for (const auto& [stage, ms] : times.stages()) state.counters[stage] = ms / n;
  state.SetLabel(ToString(engine) + " " + std::to_string(threads) + " thread(s)");
}

// Gray images of an accuracy set.
std::vector<cv::Mat> AccuracySet(int set) {
  std::vector<std::string> paths;
  if (set == 0) {
    if (const auto dir = FromEnv("HGI_DATA", "kitti_frames"))
      for (const auto& e : fs::directory_iterator(*dir))
        if (e.path().extension() == ".png") paths.push_back(e.path().string());
  } else if (const char* dir = std::getenv("HGI_INT8_RENDERS"); dir && fs::is_directory(dir)) {
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.path().extension() == ".png") paths.push_back(e.path().string());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<cv::Mat> images;
  for (const auto& p : paths) images.push_back(cv::imread(p, cv::IMREAD_GRAYSCALE));
  return images;
}

void BM_Int8Accuracy(benchmark::State& state) {
  const int set = static_cast<int>(state.range(0));
  const int width = static_cast<int>(state.range(1));
  std::string why;
  auto fp = Extractor(SuperPointEngine::kTorch, width, 1, &why);
  auto q = fp ? Extractor(SuperPointEngine::kTorchInt8, width, 1, &why) : nullptr;
  if (!q) return state.SkipWithError(why.c_str());
  const std::vector<cv::Mat> images = AccuracySet(set);
  if (images.empty())
    return state.SkipWithError(set == 0 ? "no kitti_frames (set HGI_DATA)"
                                        : "no renders (set HGI_INT8_RENDERS)");
  auto& fpt = static_cast<feature::SuperPointTorchExtractor&>(*fp);
  auto& qt = static_cast<feature::SuperPointTorchExtractor&>(*q);
  double same = 0, within = 0, cosine = 0, kp_float = 0, kp_int8 = 0, reference = 0;
  for (auto _ : state) {
    for (const cv::Mat& image : images) {
      cv::Mat working;
      cv::resize(image, working, feature::SuperPointWorkingSize(image.size(), width), 0, 0,
                 cv::INTER_AREA);
      const auto tf = fpt.infer(working);
      const auto tq = qt.infer(working);
      const auto a = feature::PostprocessSuperPoint(tf, fpt.settings().postprocess);
      const auto b = feature::PostprocessSuperPoint(tq, qt.settings().postprocess);
      kp_float += a.size();
      kp_int8 += b.size();
      for (const auto& k : a.keypoints) {
        double best = 1e9;
        for (const auto& o : b.keypoints)
          best = std::min<double>(best, std::hypot(k.pt.x - o.pt.x, k.pt.y - o.pt.y));
        same += best < 0.5;
        within += best <= 1.0;
      }
      const cv::Mat da = feature::SampleSuperPointDescriptors(tf.desc, a.keypoints);
      const cv::Mat db = feature::SampleSuperPointDescriptors(tq.desc, a.keypoints);
      for (int r = 0; r < da.rows; ++r) cosine += da.row(r).dot(db.row(r));
      reference += a.size();
    }
  }
  state.counters["frames"] = static_cast<double>(images.size());
  state.counters["kp_float"] = kp_float / images.size() / state.iterations();
  state.counters["kp_int8"] = kp_int8 / images.size() / state.iterations();
  state.counters["same_px"] = same / reference;
  state.counters["within_1px"] = within / reference;
  state.counters["desc_cosine"] = cosine / reference;
  state.SetLabel(std::string(set == 0 ? "real KITTI 06" : "renders") + " at width " +
                 std::to_string(width));
}

BENCHMARK(BM_Extract)
    ->ArgsProduct({{0, 1, 2}, {320, 416, 512, 616}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_HgiTriple)
    ->ArgsProduct({{0, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_Int8Accuracy)
    ->ArgsProduct({{0, 1}, {320, 416, 512, 616}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace hgi::bench
