#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hgi/feature/saliency_model.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::feature {
namespace {

void ExpectUnitHeatmap(const cv::Mat& map, cv::Size size) {
  ASSERT_EQ(map.type(), CV_32F);
  ASSERT_EQ(map.size(), size);
  double lo = 0, hi = 0;
  cv::minMaxLoc(map, &lo, &hi);
  EXPECT_EQ(lo, 0);
  EXPECT_NEAR(hi, 1, 1e-6);
}

// Spread of a heatmap: a uniform (or nearly uniform) map has a tiny standard deviation.
double StdDev(const cv::Mat& map) {
  cv::Scalar mean, stddev;
  cv::meanStdDev(map, mean, stddev);
  return stddev[0];
}

TEST(SaliencyModel, LetterboxKeepsAspectAndCentres) {
  EXPECT_EQ(LetterboxRect({1241, 376}, {640, 480}), cv::Rect(0, 143, 640, 194));
  EXPECT_EQ(LetterboxRect({752, 480}, {640, 480}), cv::Rect(0, 35, 640, 409));
  EXPECT_EQ(LetterboxRect({640, 480}, {640, 480}), cv::Rect(0, 0, 640, 480));
  EXPECT_EQ(LetterboxRect({768, 1024}, {640, 480}), cv::Rect(140, 0, 360, 480));
}

TEST(SaliencyModel, SpectralResidualFindsTheOddObject) {
  // A plain background with one small bright square: spectral residual singles it out.
  cv::Mat img(240, 320, CV_8U, cv::Scalar(100));
  cv::rectangle(img, cv::Rect(200, 60, 24, 24), cv::Scalar(250), cv::FILLED);
  SpectralResidualSaliency model;
  EXPECT_EQ(model.name(), "spectral-residual");
  const cv::Mat map = model.compute(img);
  ExpectUnitHeatmap(map, img.size());
  EXPECT_GT(cv::mean(map(cv::Rect(200, 60, 24, 24)))[0],
            4 * cv::mean(map(cv::Rect(20, 150, 60, 60)))[0]);
  cv::Mat bgr;
  cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
  ExpectUnitHeatmap(model.compute(bgr), img.size());
}

TEST(SaliencyModel, OnnxModelOnARealFrameIsNotUniform) {
  HGI_REQUIRE_MODEL(model_path, "attention_center_saliency.onnx");
  HGI_REQUIRE_DATA(frame_path, "kitti_frames/kitti06-12.png");
  OnnxSaliencyModel model(model_path, {});
  EXPECT_EQ(model.name(), "onnx:attention_center_saliency.onnx");
  const cv::Mat gray = cv::imread(frame_path, cv::IMREAD_GRAYSCALE);
  const cv::Mat map = model.compute(gray);
  ExpectUnitHeatmap(map, gray.size());
  // Not uniform: a uniform map has no spread; this one is peaky, as the models README says
  // (one or a few blobs), so its spread is several times its mean.
  const double mean = cv::mean(map)[0], spread = StdDev(map);
  const cv::Mat spectral = SpectralResidualSaliency().compute(gray);
  std::cout << "[saliency] kitti06-12: attention-centre mean " << mean << " std " << spread
            << "; spectral residual mean " << cv::mean(spectral)[0] << " std " << StdDev(spectral)
            << "\n";
  EXPECT_GT(spread, 0.03);
  EXPECT_GT(spread, mean);
  // The fallback on the same frame is not uniform either.
  EXPECT_GT(StdDev(spectral), 0.03);
}

TEST(SaliencyModel, ModelFileProblemsAreClearErrors) {
  testing::TempDir dir;
  const auto message = [](const std::string& path) {
    try {
      OnnxSaliencyModel model(path, {});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir.file("absent.onnx")).find("model file not found"), std::string::npos);
  std::ofstream(dir.file("garbage.onnx")) << "this is not a protobuf";
  EXPECT_NE(message(dir.file("garbage.onnx")).find("cannot load ONNX model"), std::string::npos);
  EXPECT_NE(message(dir.path().string()).find("not a file"), std::string::npos);
}

TEST(SaliencyModel, SuperPointFileIsRejectedAsASaliencyModel) {
  HGI_REQUIRE_MODEL(superpoint, "superpoint_v1.onnx");
  try {
    OnnxSaliencyModel model(superpoint, {});
    FAIL() << "a SuperPoint file was accepted as a saliency model";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a saliency model"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("superpoint_v1.onnx"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hgi::feature
