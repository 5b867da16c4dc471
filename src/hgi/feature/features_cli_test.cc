// The `hgi_slam features` command: overlays and a JSON summary; clear errors on bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "feature_test_data.h"
#include "hgi/feature/superpoint_torch.h"
#include "test_data.h"

namespace hgi::feature {
namespace {

namespace fs = std::filesystem;
using hgi::testing::RunHgiSlam;
using hgi::testing::ScopedEnv;
using hgi::testing::TempDir;

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// A small textured image folder (a folder sequence) of `n` frames.
std::string WriteFolder(const TempDir& dir, int n) {
  const fs::path folder = dir.path() / "frames";
  fs::create_directories(folder);
  cv::Mat big(300, 420, CV_8U);
  cv::randu(big, 0, 255);
  cv::GaussianBlur(big, big, cv::Size(5, 5), 0);
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    cv::imwrite((folder / name).string(), big(cv::Rect(4 * i, 0, 320, 240)));
  }
  return folder.string();
}

TEST(FeaturesCommand, ModelFreeRunOnASequenceWritesOverlaysAndSummary) {
  TempDir dir;
  const std::string folder = WriteFolder(dir, 6);
  std::string output;
  // --models pointing at an empty folder, and no TorchScript folder in the environment: both
  // backends fall back, with warnings.
  fs::create_directories(dir.path() / "no_models");
  const ScopedEnv no_torch_models(hgi::feature::kTorchModelsEnvironmentVariable, "");
  const int rc = RunHgiSlam("features " + folder + " --out " + dir.file("out") + " --models " +
                                dir.file("no_models") + " --frame 1 --count 2",
                            &output);
  ASSERT_EQ(rc, 0) << output;
  EXPECT_NE(output.find("fall back to SIFT"), std::string::npos) << output;
  EXPECT_NE(output.find("spectral residual"), std::string::npos) << output;
  for (const char* name :
       {"frame_000001_geometric.png", "frame_000001_salient.png", "frame_000001_saliency.png",
        "frame_000004_geometric.png", "summary.json"})
    EXPECT_TRUE(fs::exists(dir.path() / "out" / name)) << name;
  const auto summary = ReadJson(dir.file("out/summary.json"));
  EXPECT_NE(summary["backends"]["geometric"].get<std::string>().find("sift"), std::string::npos);
  ASSERT_EQ(summary["frames"].size(), 2u);
  const auto& frame = summary["frames"][0];
  EXPECT_EQ(frame["frame"], 1);
  EXPECT_EQ(frame["triple"], nlohmann::json({0, 1, 2}));
  EXPECT_GT(frame["counts"]["geometric_merged"].get<int>(), 0);
  EXPECT_GT(frame["counts"]["salient_descriptors"].get<int>(), 0);
  for (const char* stage : {"sift", "diversity_filter", "triple_merge", "saliency_model",
                            "salient_keypoints", "salient_descriptors", "total"})
    EXPECT_TRUE(frame["times_ms"].contains(stage)) << stage;
  const cv::Mat overlay = cv::imread(dir.file("out/frame_000001_geometric.png"));
  EXPECT_EQ(overlay.size(), cv::Size(320, 240));
  EXPECT_EQ(overlay.channels(), 3);
}

TEST(FeaturesCommand, RealKittiFrameWithTheSharedModels) {
  HGI_REQUIRE_MODEL(models, "superpoint_v1.onnx");
  HGI_REQUIRE_MODEL(saliency, "attention_center_saliency.onnx");
  HGI_REQUIRE_DATA(frame, test_data::KittiFramePath(12));
  // The ONNX engine is what this test checks; TorchScript files in the environment would win.
  const ScopedEnv no_torch_models(hgi::feature::kTorchModelsEnvironmentVariable, "");
  TempDir dir;
  std::string output;
  const std::string models_dir = fs::path(models).parent_path().string();
  ASSERT_EQ(
      RunHgiSlam("features " + frame + " --out " + dir.file("out") + " --models " + models_dir,
                 &output),
      0)
      << output;
  const auto summary = ReadJson(dir.file("out/summary.json"));
  EXPECT_NE(summary["backends"]["geometric"].get<std::string>().find("superpoint-dnn"),
            std::string::npos);
  EXPECT_NE(summary["backends"]["saliency"].get<std::string>().find("attention_center"),
            std::string::npos);
  EXPECT_EQ(summary["frames"][0]["triple"], nlohmann::json({nullptr, 0, nullptr}));
  EXPECT_GE(summary["frames"][0]["counts"]["geometric_raw"][1].get<int>(), 200);
  EXPECT_GT(summary["frames"][0]["times_ms"]["superpoint_inference"].get<double>(), 0);
}

TEST(FeaturesCommand, BadInputGivesOneLineErrors) {
  TempDir dir;
  std::string output;
  EXPECT_EQ(RunHgiSlam("features " + dir.file("missing.png") + " --out " + dir.file("o"), &output),
            2)
      << output;
  EXPECT_NE(output.find("missing.png"), std::string::npos) << output;

  std::ofstream(dir.file("corrupt.png")) << "not a png";
  EXPECT_EQ(RunHgiSlam("features " + dir.file("corrupt.png") + " --out " + dir.file("o"), &output),
            2)
      << output;
  EXPECT_NE(output.find("cannot read image"), std::string::npos) << output;

  cv::imwrite(dir.file("ok.png"), cv::Mat(64, 64, CV_8U, cv::Scalar(7)));
  EXPECT_EQ(RunHgiSlam("features " + dir.file("ok.png") + " --out " + dir.file("o") +
                           " --superpoint " + dir.file("nope.onnx"),
                       &output),
            2);
  EXPECT_NE(output.find("nope.onnx: model file not found"), std::string::npos) << output;

  std::ofstream(dir.file("broken.onnx")) << "garbage";
  EXPECT_EQ(RunHgiSlam("features " + dir.file("ok.png") + " --out " + dir.file("o") +
                           " --saliency " + dir.file("broken.onnx"),
                       &output),
            2);
  EXPECT_NE(output.find("broken.onnx: cannot load ONNX model"), std::string::npos) << output;

  EXPECT_EQ(
      RunHgiSlam("features " + dir.file("ok.png") + " --out " + dir.file("o") + " --width 100",
                 &output),
      2);
  EXPECT_NE(output.find("multiple of 8"), std::string::npos) << output;

  const std::string folder = WriteFolder(dir, 3);
  EXPECT_EQ(RunHgiSlam("features " + folder + " --out " + dir.file("o") + " --frame 2", &output),
            2);
  EXPECT_NE(output.find("needs frames up to 3"), std::string::npos) << output;
}

}  // namespace
}  // namespace hgi::feature
