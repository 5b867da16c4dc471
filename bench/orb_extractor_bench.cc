// ORB extraction time (ORB-SLAM distribution, 2000 features) at half and full KITTI size,
// with each sub-pixel refinement (third argument: 0 none, 1 fast, 2 harris).
// Uses a real KITTI frame when HGI_DATA is set, else a synthetic textured image.
// OpenCV runs on one thread here, so that the CPU time counts the resizing and smoothing that
// its thread pool would otherwise do outside the measured thread.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hgi/feature/orb_extractor.h"

namespace {

cv::Mat Input(cv::Size size) {
  cv::Mat img;
  if (const char* data = std::getenv("HGI_DATA")) {
    const std::string p = std::string(data) + "/kitti_frames/kitti06-12.png";
    if (std::filesystem::exists(p)) img = cv::imread(p, cv::IMREAD_GRAYSCALE);
  }
  if (img.empty()) {
    img = cv::Mat(376, 1241, CV_8U);
    cv::randu(img, 0, 255);
    cv::GaussianBlur(img, img, cv::Size(5, 5), 1.5);
  }
  cv::resize(img, img, size, 0, 0, cv::INTER_AREA);
  return img;
}

void BM_OrbExtract(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat img = Input({static_cast<int>(state.range(0)), static_cast<int>(state.range(1))});
  hgi::feature::OrbSettings settings;
  settings.sub_pixel.score = static_cast<hgi::feature::SubPixelScore>(state.range(2));
  const hgi::feature::OrbExtractor orb(settings);
  std::size_t n = 0;
  for (auto _ : state) {
    auto f = orb.extract(img);
    n = f.keypoints.size();
    benchmark::DoNotOptimize(f.descriptors.data);
  }
  state.counters["keypoints"] = static_cast<double>(n);
}
BENCHMARK(BM_OrbExtract)
    ->ArgsProduct({{613}, {185}, {0, 1, 2}})
    ->ArgsProduct({{920}, {278}, {0}})  // the automatic enlargement of the renders, 1.5
    ->ArgsProduct({{1226}, {370}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
