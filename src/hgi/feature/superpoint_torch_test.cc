// The libtorch SuperPoint backend: the shared extraction path, the float TorchScript against
// OpenCV dnn and the int8 file against float on a real KITTI frame (skipped, with the reason,
// when this build has no libtorch or $HGI_TORCH_MODELS lacks the exported files), and the
// fallback to OpenCV dnn.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "feature_test_data.h"
#include "hgi/feature/hgi_features.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/feature/superpoint_torch.h"
#include "hgi/util/error.h"

namespace hgi::feature {
namespace {

namespace fs = std::filesystem;

using testing::ScopedEnv;

std::optional<std::string> TorchModel(const char* file) {
  const char* dir = std::getenv(kTorchModelsEnvironmentVariable);
  if (!dir || !*dir || !fs::exists(fs::path(dir) / file)) return std::nullopt;
  return (fs::path(dir) / file).string();
}

#define HGI_REQUIRE_TORCH_MODEL(var, file, int8)                                             \
  if (const std::string why = TorchSuperPointUnavailable(int8); !why.empty())               \
    GTEST_SKIP() << "libtorch backend unavailable: " << why;                                 \
  const auto var##_opt = TorchModel(file);                                                   \
  if (!var##_opt)                                                                            \
    GTEST_SKIP() << file << " not found in $" << kTorchModelsEnvironmentVariable            \
                 << " (tools/export_superpoint_torch.py writes it)";                         \
  const std::string var = *var##_opt

// Agreement of two backends on one image at the working resolution: the share of `reference`
// keypoints with an `other` keypoint within `radius_px` working pixels, and the mean cosine of
// the two backends' descriptors sampled at the reference keypoints.
struct Agreement {
  double within = 0;
  double cosine = 0;
};

Agreement Compare(const std::vector<cv::KeyPoint>& reference,
                  const std::vector<cv::KeyPoint>& other, const SuperPointTensors& reference_tensors,
                  const SuperPointTensors& other_tensors, double radius_px) {
  Agreement a;
  int near = 0;
  for (const auto& kp : reference) {
    for (const auto& o : other) {
      if (std::hypot(kp.pt.x - o.pt.x, kp.pt.y - o.pt.y) <= radius_px) {
        ++near;
        break;
      }
    }
  }
  a.within = reference.empty() ? 0 : double(near) / reference.size();
  const cv::Mat d_ref = SampleSuperPointDescriptors(reference_tensors.desc, reference);
  const cv::Mat d_other = SampleSuperPointDescriptors(other_tensors.desc, reference);
  for (int r = 0; r < d_ref.rows; ++r) a.cosine += d_ref.row(r).dot(d_other.row(r));
  a.cosine /= std::max(1, d_ref.rows);
  return a;
}

// Both backends on KITTI 06 frame 12 at the default working width: features in image pixels,
// raw tensors and keypoints at the working size.
struct BackendRun {
  GeometricFeatures features;
  SuperPointTensors tensors;
  std::vector<cv::KeyPoint> working_keypoints;
};

template <typename Extractor>
BackendRun RunOn(Extractor& extractor, const cv::Mat& gray) {
  BackendRun run;
  run.features = extractor.extract(gray);
  cv::Mat working;
  cv::resize(gray, working, SuperPointWorkingSize(gray.size(), extractor.settings().width), 0, 0,
             cv::INTER_AREA);
  run.tensors = extractor.infer(working);
  run.working_keypoints = PostprocessSuperPoint(run.tensors, {}).keypoints;
  return run;
}

TEST(SuperPointExtraction, KeypointsAreMappedFromTheWorkingSizeToTheImage) {
  // One confident cell: logits favour position (row 2, col 5) of cell (1, 3).
  const cv::Mat gray(96, 160, CV_8U, cv::Scalar(0));
  SuperPointSettings settings;
  settings.width = 80;  // working size 80x48: cells 10x6, image pixels per working pixel 2
  int semi_size[] = {1, kSuperPointSemiChannels, 6, 10};
  int desc_size[] = {1, 4, 6, 10};
  cv::Size seen;
  const SuperPointInference infer = [&](const cv::Mat& working) {
    seen = working.size();
    SuperPointTensors t{cv::Mat(4, semi_size, CV_32F, cv::Scalar(0)),
                        cv::Mat(4, desc_size, CV_32F, cv::Scalar(1))};
    // Every cell says "no keypoint" (dustbin) except that one.
    for (int c = 0; c < 6 * 10; ++c) t.semi.ptr<float>(0, kSuperPointSemiChannels - 1)[c] = 10;
    t.semi.ptr<float>(0, 2 * 8 + 5)[1 * 10 + 3] = 20;
    return t;
  };
  StageTimes times;
  const GeometricFeatures f = ExtractSuperPoint(gray, settings, infer, &times);
  EXPECT_EQ(seen, cv::Size(80, 48));
  ASSERT_EQ(f.size(), 1u);
  // Working pixel (3*8+5, 1*8+2) = (29, 10); its centre maps to image pixel 2*x + 0.5.
  EXPECT_FLOAT_EQ(f.keypoints[0].pt.x, 58.5f);
  EXPECT_FLOAT_EQ(f.keypoints[0].pt.y, 20.5f);
  EXPECT_NEAR(cv::norm(f.descriptors.row(0)), 1.0, 1e-6);
  EXPECT_GT(times.ms("superpoint_inference") + times.ms("superpoint_postprocess"), 0);
}

TEST(SuperPointTorch, FloatTorchScriptMatchesOpenCvDnnOnARealFrame) {
  HGI_REQUIRE_DATA(frame, test_data::KittiFramePath(12));
  HGI_REQUIRE_MODEL(onnx, kSuperPointModelFile);
  HGI_REQUIRE_TORCH_MODEL(pt, kSuperPointTorchFloatFile, false);
  const cv::Mat gray = cv::imread(frame, cv::IMREAD_GRAYSCALE);
  SuperPointDnnExtractor dnn(onnx, {});
  SuperPointTorchExtractor torch(pt, false, {});
  EXPECT_EQ(torch.name(), "superpoint-torch");
  EXPECT_EQ(torch.descriptorSize(), 256);
  const BackendRun a = RunOn(dnn, gray);
  const BackendRun b = RunOn(torch, gray);
  // Same weights, float both: the outputs agree to float rounding.
  EXPECT_LT(cv::norm(a.tensors.semi, b.tensors.semi, cv::NORM_INF), 1e-3);
  EXPECT_LT(cv::norm(a.tensors.desc, b.tensors.desc, cv::NORM_INF), 1e-2);
  ASSERT_GT(a.features.size(), 100u);
  EXPECT_NEAR(double(b.features.size()), double(a.features.size()), 2);
  const Agreement g =
      Compare(a.working_keypoints, b.working_keypoints, a.tensors, b.tensors, 1.0);
  EXPECT_GE(g.within, 0.99);
  EXPECT_GE(g.cosine, 0.9999);
}

TEST(SuperPointTorch, Int8KeepsTheFloatKeypointsAndDescriptorsOnARealFrame) {
  HGI_REQUIRE_DATA(frame, test_data::KittiFramePath(12));
  HGI_REQUIRE_TORCH_MODEL(float_pt, kSuperPointTorchFloatFile, false);
  HGI_REQUIRE_TORCH_MODEL(int8_pt, kSuperPointTorchInt8File, true);
  const cv::Mat gray = cv::imread(frame, cv::IMREAD_GRAYSCALE);
  SuperPointTorchExtractor fp(float_pt, false, {});
  SuperPointTorchExtractor q(int8_pt, true, {});
  EXPECT_EQ(q.name(), "superpoint-torch-int8");
  const BackendRun a = RunOn(fp, gray);
  const BackendRun b = RunOn(q, gray);
  ASSERT_GT(a.features.size(), 100u);
  // Issue 10's accuracy targets: 95% of the keypoints within one pixel (at the working
  // resolution, where they are detected), mean descriptor cosine 0.99.
  const Agreement g =
      Compare(a.working_keypoints, b.working_keypoints, a.tensors, b.tensors, 1.0);
  std::cout << "[superpoint-torch-int8] kitti06-12: " << b.features.size() << " / "
            << a.features.size() << " keypoints, " << g.within << " within 1 px, cosine "
            << g.cosine << "\n";
  EXPECT_GE(g.within, 0.95);
  EXPECT_GE(g.cosine, 0.99);
}

TEST(SuperPointTorch, WithoutTheTorchFilesTheEngineFallsBackToOpenCvDnn) {
  HGI_REQUIRE_MODEL(onnx, kSuperPointModelFile);
  testing::TempDir empty;
  ScopedEnv torch_env(kTorchModelsEnvironmentVariable, empty.path().string());
  ModelOptions models;
  models.models_dir = fs::path(onnx).parent_path().string();
  HgiFeatureSettings settings;
  for (const SuperPointEngine engine : {SuperPointEngine::kAuto, SuperPointEngine::kTorchInt8,
                                        SuperPointEngine::kTorch}) {
    settings.superpoint.engine = engine;
    const auto chosen = CreateGeometricExtractor(settings, models);
    EXPECT_EQ(chosen.backend->name(), "superpoint-dnn") << ToString(engine);
    EXPECT_NE(chosen.description.find("unavailable"), std::string::npos) << chosen.description;
  }
  settings.superpoint.engine = SuperPointEngine::kDnn;
  const auto dnn = CreateGeometricExtractor(settings, models);
  EXPECT_EQ(dnn.backend->name(), "superpoint-dnn");
  EXPECT_EQ(dnn.description.find("unavailable"), std::string::npos) << dnn.description;
}

TEST(SuperPointTorch, Int8NeedsVnniAndEveryTorchEngineNeedsLibtorch) {
  // The rule the backend choice applies before it falls back to OpenCV dnn float, on every
  // combination (this machine shows only one of them).
  const TorchSupport no_vnni{true, false}, no_torch{false, true}, both{true, true};
  EXPECT_NE(TorchSuperPointUnavailable(true, no_vnni).find("VNNI"), std::string::npos);
  EXPECT_EQ(TorchSuperPointUnavailable(false, no_vnni), "");  // float needs no VNNI
  for (const bool int8 : {false, true}) {
    EXPECT_NE(TorchSuperPointUnavailable(int8, no_torch).find("libtorch"), std::string::npos);
    EXPECT_EQ(TorchSuperPointUnavailable(int8, both), "");
  }
  EXPECT_EQ(TorchSuperPointUnavailable(true), TorchSuperPointUnavailable(true, TorchSupportHere()));
}

TEST(SuperPointTorch, ExportedFilesAreFoundThroughTheEnvironment) {
  HGI_REQUIRE_TORCH_MODEL(int8_pt, kSuperPointTorchInt8File, true);
  HgiFeatureSettings settings;  // engine auto: int8 when it can run
  settings.superpoint.threads = 2;
  const auto chosen = CreateGeometricExtractor(settings, {});
  EXPECT_EQ(chosen.backend->name(), "superpoint-torch-int8");
  EXPECT_NE(chosen.description.find(int8_pt), std::string::npos) << chosen.description;
  EXPECT_NE(chosen.description.find("2 thread(s)"), std::string::npos) << chosen.description;
  HGI_REQUIRE_MODEL(onnx, kSuperPointModelFile);
  // A models folder that holds the ONNX file but not the derived TorchScript ones (as --models
  // ../shared/models) does not hide $HGI_TORCH_MODELS.
  testing::TempDir onnx_only;
  fs::create_symlink(onnx, onnx_only.path() / kSuperPointModelFile);
  ModelOptions onnx_folder;
  onnx_folder.models_dir = onnx_only.path().string();
  const auto beside = CreateGeometricExtractor(settings, onnx_folder);
  EXPECT_EQ(beside.backend->name(), "superpoint-torch-int8");
  EXPECT_NE(beside.description.find(kTorchModelsEnvironmentVariable), std::string::npos)
      << beside.description;
  // An ONNX file named directly asks for OpenCV dnn.
  ModelOptions named;
  named.superpoint_model = onnx;
  EXPECT_EQ(CreateGeometricExtractor(settings, named).backend->name(), "superpoint-dnn");
}

TEST(SuperPointTorch, BrokenOrMissingNamedTorchFileIsAnErrorNamingIt) {
  if (const std::string why = TorchSuperPointUnavailable(false); !why.empty()) {
    // Without libtorch the backend says so and the choice falls back instead.
    EXPECT_THROW(SuperPointTorchExtractor("x.pt", false, {}), BackendUnavailable);
    GTEST_SKIP() << "libtorch backend unavailable: " << why;
  }
  testing::TempDir dir;
  const std::string broken = dir.file("broken.pt");
  std::ofstream(broken) << "not a TorchScript file";
  HgiFeatureSettings settings;
  settings.superpoint.engine = SuperPointEngine::kTorch;
  settings.superpoint.torch_model = broken;
  try {
    CreateGeometricExtractor(settings, {});
    ADD_FAILURE() << "a broken named TorchScript file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(broken), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("TorchScript"), std::string::npos) << e.what();
  }
  settings.superpoint.torch_model = dir.file("absent.pt");
  EXPECT_THROW(CreateGeometricExtractor(settings, {}), InputError);
}

TEST(SuperPointTorch, EngineAndThreadSettingsAreReadAndValidated) {
  const HgiFeatureSettings d = HgiFeatureSettings::FromSettings(io::Settings());
  EXPECT_EQ(d.superpoint.engine, SuperPointEngine::kAuto);
  EXPECT_EQ(d.superpoint.threads, 1);
  const HgiFeatureSettings s = HgiFeatureSettings::FromSettings(io::Settings::FromString(
      "HGI.SuperPoint.engine: torch-int8\nHGI.SuperPoint.threads: 2\n"
      "HGI.SuperPoint.torchModel: /m/sp.pt\n"));
  EXPECT_EQ(s.superpoint.engine, SuperPointEngine::kTorchInt8);
  EXPECT_EQ(s.superpoint.threads, 2);
  EXPECT_EQ(s.superpoint.torch_model, "/m/sp.pt");
  EXPECT_THROW(HgiFeatureSettings::FromSettings(io::Settings::FromString(
                   "HGI.SuperPoint.engine: tensorrt\n")),
               InputError);
  EXPECT_THROW(
      HgiFeatureSettings::FromSettings(io::Settings::FromString("HGI.SuperPoint.threads: 0\n")),
      InputError);
}

}  // namespace
}  // namespace hgi::feature
