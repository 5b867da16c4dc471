// The verification set of an HGI frame: the centre frame's own geometric set, unfiltered, and
// its replacing the merged set in the records the detectors verify with.

#include "hgi/loop/verification_set.h"

#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace hgi::loop {
namespace {

// Blurred noise: corners and blobs everywhere, for the model-free SIFT extractor.
cv::Mat Texture(int seed) {
  cv::Mat image(120, 200, CV_8U);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(image, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(image, image, cv::Size(5, 5), 1.5);
  return image;
}

constexpr int kMaxKeypoints = 300;

TEST(VerificationSet, IsTheCentreFramesWholeSet) {
  const cv::Mat image = Texture(1);
  feature::SiftExtractor direct(kMaxKeypoints);
  const feature::GeometricFeatures g = direct.extract(image);
  ASSERT_GT(g.size(), 50u);
  VerificationSetExtractor extractor(std::make_unique<feature::SiftExtractor>(kMaxKeypoints));
  StageTimes times;
  const VerificationFeatures v = extractor.extract(image, &times);
  // Every keypoint the extractor found, in its order, with its descriptor row as float.
  ASSERT_EQ(v.points.size(), g.size());
  ASSERT_EQ(v.descriptors.rows, static_cast<int>(g.size()));
  EXPECT_EQ(v.descriptors.type(), CV_32F);
  for (std::size_t i = 0; i < g.size(); ++i) EXPECT_EQ(v.points[i], g.keypoints[i].pt);
  EXPECT_EQ(cv::norm(v.descriptors, g.descriptors, cv::NORM_INF), 0.0);
  EXPECT_GT(times.ms("verification_set"), 0.0);
  EXPECT_THROW(VerificationSetExtractor(nullptr), std::invalid_argument);
}

TEST(VerificationSet, ReplacesTheMergedSetFrameByFrame) {
  const auto record = [](std::size_t frame, std::size_t points) {
    LoopWordsRecord r;
    r.words.frame = frame;
    r.words.features.points.assign(points, cv::Point2f(1, 2));
    r.words.features.descriptors = cv::Mat::ones(static_cast<int>(points), 4, CV_32F);
    r.times.add("superpoint_inference", 5);
    return r;
  };
  std::vector<LoopWordsRecord> records = {record(1, 10), record(4, 12)};
  records[0].words.geometric = bow::BowVector::FromUnsorted({{7, 1.0}}, false);
  std::vector<LoopWordsRecord> sets = {record(1, 40), record(4, 0)};
  sets[0].times = StageTimes();
  sets[0].times.add("verification_set", 3);
  UseVerificationSets(&records, sets);
  EXPECT_EQ(records[0].words.features.points.size(), 40u);
  EXPECT_TRUE(records[1].words.features.empty());  // a frame without keypoints has none
  EXPECT_EQ(records[0].words.geometric.size(), 1u);  // the words are the merged set's still
  EXPECT_DOUBLE_EQ(records[0].times.ms("verification_set"), 3.0);
  EXPECT_DOUBLE_EQ(records[0].times.ms("superpoint_inference"), 5.0);
  // Sets of another sequence or frame count are refused.
  std::vector<LoopWordsRecord> shifted = {record(1, 40), record(7, 40)};
  EXPECT_THROW(UseVerificationSets(&records, shifted), std::invalid_argument);
  std::vector<LoopWordsRecord> fewer = {record(1, 40)};
  EXPECT_THROW(UseVerificationSets(&records, fewer), std::invalid_argument);
}

}  // namespace
}  // namespace hgi::loop
