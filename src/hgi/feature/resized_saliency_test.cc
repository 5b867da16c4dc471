// Resized copies of the attention-centre saliency model (tools/resize_saliency_onnx.py): the
// size rule, the file lookup, the settings and the fallback to the original need no model; the
// copy itself is tested when present ($HGI_TORCH_MODELS or build/models; skipped otherwise,
// like the libtorch tests).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <optional>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "hgi/feature/hgi_features.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/feature/saliency_model.h"
#include "hgi/feature/salient_keypoints.h"
#include "hgi/feature/superpoint_torch.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::feature {
namespace {

namespace fs = std::filesystem;

// Share of the keypoints of `a` with a keypoint of `b` within 1 px.
double KeypointOverlap(const std::vector<cv::KeyPoint>& a, const std::vector<cv::KeyPoint>& b) {
  if (a.empty()) return 0;
  std::size_t hits = 0;
  for (const auto& p : a)
    for (const auto& q : b)
      if (cv::norm(p.pt - q.pt) <= 1.0) {
        ++hits;
        break;
      }
  return double(hits) / a.size();
}

double Pearson(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat ca, cb;
  cv::subtract(a, cv::mean(a), ca);
  cv::subtract(b, cv::mean(b), cb);
  return ca.dot(cb) / std::sqrt(ca.dot(ca) * cb.dot(cb));
}

TEST(ResizedSaliency, InputSizeFollowsTheImageAspect) {
  // KITTI (1241x376, 1226x370) and the half-resolution renders (613x185, 621x188): 640 wide,
  // the letterboxed height 193-194 rounded to 192.
  for (cv::Size image : {cv::Size(1241, 376), cv::Size(1226, 370), cv::Size(613, 185),
                         cv::Size(621, 188)})
    EXPECT_EQ(ResizedSaliencyInput(image, 640), cv::Size(640, 192)) << image;
  EXPECT_EQ(ResizedSaliencyInput({1241, 376}, 480), cv::Size(480, 160));
  EXPECT_EQ(ResizedSaliencyInput({1241, 376}, 320), cv::Size(320, 96));
  // EuRoC 752x480: 408.5 rounds to 416; a 4:3 camera gets the original's own size.
  EXPECT_EQ(ResizedSaliencyInput({752, 480}, 640), cv::Size(640, 416));
  EXPECT_EQ(ResizedSaliencyInput({752, 480}, 480), cv::Size(480, 320));
  EXPECT_EQ(ResizedSaliencyInput({640, 480}, 640), cv::Size(640, 480));
  // A very wide image still gets one stride of height.
  EXPECT_EQ(ResizedSaliencyInput({4000, 100}, 320), cv::Size(320, 32));
  EXPECT_EQ(ResizedSaliencyFileName({640, 192}), "attention_center_saliency_640x192.onnx");
}

TEST(ResizedSaliency, LookupTakesTheFirstFolderThatHasTheFile) {
  testing::TempDir a, b;
  const cv::Size input(640, 192);
  EXPECT_EQ(FindResizedSaliencyModel({a.path().string(), b.path().string()}, input), "");
  std::ofstream(b.file(ResizedSaliencyFileName(input))) << "x";
  EXPECT_EQ(FindResizedSaliencyModel({"", a.path().string(), b.path().string()}, input),
            b.file(ResizedSaliencyFileName(input)));
  std::ofstream(a.file(ResizedSaliencyFileName(input))) << "x";
  EXPECT_EQ(FindResizedSaliencyModel({a.path().string(), b.path().string()}, input),
            a.file(ResizedSaliencyFileName(input)));
  // Another size is another file; a folder of that name is not a model.
  EXPECT_EQ(FindResizedSaliencyModel({a.path().string()}, {480, 160}), "");
  fs::create_directory(a.path() / ResizedSaliencyFileName({320, 96}));
  EXPECT_EQ(FindResizedSaliencyModel({a.path().string()}, {320, 96}), "");
}

TEST(ResizedSaliency, SettingsAreReadAndValidated) {
  const HgiFeatureSettings d = HgiFeatureSettings::FromSettings(io::Settings::FromString(""));
  EXPECT_EQ(d.onnx_saliency.threads, 0);
  EXPECT_EQ(d.resized_saliency.width % kSaliencyInputMultiple, 0);
  const HgiFeatureSettings s = HgiFeatureSettings::FromSettings(
      io::Settings::FromString("HGI.Saliency.width: 480\nHGI.Saliency.threads: 1\n"));
  EXPECT_EQ(s.resized_saliency.width, 480);
  EXPECT_EQ(s.onnx_saliency.threads, 1);
  for (const char* bad : {"HGI.Saliency.width: 500", "HGI.Saliency.width: -32",
                          "HGI.Saliency.threads: -1"}) {
    try {
      HgiFeatureSettings::FromSettings(io::Settings::FromString(bad, "bad.yaml"));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("bad.yaml: HGI.Saliency.", 0), 0u) << e.what();
    }
  }
}

TEST(ResizedSaliency, OnlyAFoundOriginalWithItsOwnInputIsResized) {
  HgiFeatureSettings s;
  s.resized_saliency.width = 640;
  const ModelLocation found{"/m/attention_center_saliency.onnx", false, "$HGI_MODELS"};
  const ModelLocation named{"/m/attention_center_saliency.onnx", true, "HGI.Saliency.model"};
  EXPECT_TRUE(UsesResizedSaliency(s, found));
  EXPECT_FALSE(UsesResizedSaliency(s, named));  // a file named directly runs as given
  HgiFeatureSettings off = s;
  off.resized_saliency.width = 0;
  EXPECT_FALSE(UsesResizedSaliency(off, found));
  HgiFeatureSettings other_input = s;
  other_input.onnx_saliency.input_width = 256;
  other_input.onnx_saliency.input_height = 192;
  EXPECT_FALSE(UsesResizedSaliency(other_input, found));
  HgiFeatureSettings stretch = s;
  stretch.onnx_saliency.resize = SaliencyResize::kStretch;
  EXPECT_FALSE(UsesResizedSaliency(stretch, found));
  // The original's folder is searched last.
  const auto dirs = ResizedSaliencyDirs(found);
  ASSERT_FALSE(dirs.empty());
  EXPECT_EQ(dirs.back(), "/m");
}

TEST(ResizedSaliency, WithoutACopyTheOriginalRunsUnchanged) {
  HGI_REQUIRE_MODEL(model_path, kSaliencyModelFile);
  HGI_REQUIRE_DATA(frame_path, "kitti_frames/kitti06-12.png");
  const cv::Mat gray = cv::imread(frame_path, cv::IMREAD_GRAYSCALE);
  testing::TempDir empty;
  AspectSaliencyModel model(std::make_unique<OnnxSaliencyModel>(model_path, OnnxSaliencySettings{}),
                            {empty.path().string()}, ResizedSaliencySettings{640}, 0);
  const cv::Mat map = model.compute(gray);
  EXPECT_EQ(model.resizedPath(), "");
  EXPECT_EQ(model.name(), "onnx:attention_center_saliency.onnx");
  OnnxSaliencyModel original(model_path, {});
  EXPECT_EQ(cv::norm(map, original.compute(gray), cv::NORM_INF), 0);
  // A copy that does not load (not an ONNX file) also leaves the original running.
  std::ofstream(empty.file(ResizedSaliencyFileName({640, 192}))) << "not a model";
  model.prepare({10, 10});
  EXPECT_EQ(cv::norm(model.compute(gray), map, cv::NORM_INF), 0);
  EXPECT_EQ(model.resizedPath(), "");
}

// The resized copy for KITTI at width 640, from where hgi-slam looks for it.
std::optional<std::string> ResizedCopy(cv::Size input) {
  const ModelLocation nowhere;
  const std::string path = FindResizedSaliencyModel(ResizedSaliencyDirs(nowhere), input);
  if (path.empty()) return std::nullopt;
  return path;
}

// Median Pearson r of the copy's map against the original's over the real KITTI frames, from
// tools/saliency_size_similarity.py (docs/BENCHMARKS.md, issue 10); the threshold is below the
// measured value with a margin (over these six frames, 640x192: median 0.41, 0.06 to 0.64;
// 320x96, the default: median 0.33, -0.01 to 0.62).
// The map is not the original's: the normalisation statistics
// now leave out most of the padding, and the model is sensitive to placement (the original
// with the image moved down 1 px in its own canvas gives a median r of 0.70).
struct CopyExpectation {
  cv::Size input;
  double min_median_pearson;
};

TEST(ResizedSaliency, CopyRunsAtItsSizeAndFollowsTheOriginal) {
  HGI_REQUIRE_MODEL(model_path, kSaliencyModelFile);
  HGI_REQUIRE_DATA(frames_dir, "kitti_frames");
  std::vector<cv::Mat> frames;
  for (const char* name : {"kitti06-01.png", "kitti06-12.png", "kitti06-13.png",
                           "kitti06-435.png", "kitti06-436.png", "kitti06-12-R.png"})
    frames.push_back(cv::imread((fs::path(frames_dir) / name).string(), cv::IMREAD_GRAYSCALE));
  OnnxSaliencyModel original(model_path, {});
  std::vector<cv::Mat> references;
  for (const cv::Mat& f : frames) references.push_back(original.compute(f));
  // For scale: the salient keypoints of the model-free fallback's map against the original's.
  SpectralResidualSaliency spectral;
  for (std::size_t i = 0; i < frames.size(); ++i)
    std::cout << "[saliency] spectral residual frame " << i << ": salient keypoints within 1 px "
              << "of the original's: "
              << KeypointOverlap(DetectSalientKeypoints(frames[i], spectral.compute(frames[i]), {}).keypoints,
                                 DetectSalientKeypoints(frames[i], references[i], {}).keypoints)
              << "\n";
  int tested = 0;
  for (const CopyExpectation& e : {CopyExpectation{{640, 192}, 0.3}, CopyExpectation{{320, 96}, 0.2}}) {
    const auto copy = ResizedCopy(e.input);
    if (!copy) continue;
    ++tested;
    AspectSaliencyModel model(std::make_unique<OnnxSaliencyModel>(model_path, OnnxSaliencySettings{}),
                              ResizedSaliencyDirs({}), ResizedSaliencySettings{e.input.width}, 0);
    model.prepare(frames.front().size());
    EXPECT_EQ(model.resizedPath(), *copy);
    EXPECT_EQ(model.name(), "onnx:" + ResizedSaliencyFileName(e.input));
    std::vector<double> r;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const cv::Mat map = model.compute(frames[i]);
      ASSERT_EQ(map.size(), frames[i].size());
      r.push_back(Pearson(map, references[i]));
      const double overlap =
          KeypointOverlap(DetectSalientKeypoints(frames[i], map, {}).keypoints,
                          DetectSalientKeypoints(frames[i], references[i], {}).keypoints);
      std::cout << "[saliency] " << ResizedSaliencyFileName(e.input) << " frame " << i
                << ": Pearson r " << r.back() << " against the 640x480 letterbox; salient "
                << "keypoints within 1 px of the original's: " << overlap << "\n";
    }
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    EXPECT_GT(r[r.size() / 2], e.min_median_pearson);
  }
  if (tested == 0)
    GTEST_SKIP() << "no resized saliency model in $HGI_TORCH_MODELS or build/models "
                    "(bash tools/make_saliency_models.sh)";
}

}  // namespace
}  // namespace hgi::feature
