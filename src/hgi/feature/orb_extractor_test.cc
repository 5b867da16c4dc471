#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hgi/feature/orb_extractor.h"
#include "test_data.h"

namespace hgi::feature {
namespace {

// A textured test image: random rectangles and circles over smooth noise, so FAST finds
// corners everywhere and a rotated copy can be matched.
cv::Mat TexturedImage(cv::Size size, int seed) {
  cv::RNG rng(static_cast<uint64_t>(seed));
  cv::Mat img(size, CV_8U, cv::Scalar(128));
  for (int i = 0; i < 400; ++i) {
    const cv::Point p(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const int r = rng.uniform(3, 25);
    const cv::Scalar c(rng.uniform(0, 255));
    if (i % 2)
      cv::rectangle(img, p, p + cv::Point(r, rng.uniform(3, 25)), c, cv::FILLED);
    else
      cv::circle(img, p, r, c, cv::FILLED);
  }
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  return img;
}

TEST(OrbExtractor, FeaturesPerLevelFollowTheScaleSeries) {
  OrbExtractor orb;
  const auto& n = orb.featuresPerLevel();
  ASSERT_EQ(n.size(), 8u);
  int total = 0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    total += n[i];
    if (i > 0 && i + 1 < n.size()) {
      EXPECT_NEAR(double(n[i - 1]) / n[i], 1.2, 0.05);
    }
  }
  EXPECT_EQ(total, 2000);
}

TEST(OrbExtractor, CountAndDistributionOverTheImage) {
  const cv::Mat img = TexturedImage({640, 480}, 1);
  OrbExtractor orb;
  const OrbFeatures f = orb.extract(img);
  EXPECT_GT(f.keypoints.size(), 1600u);
  EXPECT_LE(f.keypoints.size(), 2000u);
  ASSERT_EQ(f.descriptors.rows, static_cast<int>(f.keypoints.size()));
  EXPECT_EQ(f.descriptors.cols, 32);
  // Every cell of a 4x4 grid over the image holds a fair share of the level-0 corners.
  int grid[4][4] = {};
  int level0 = 0;
  std::vector<int> per_level(8, 0);
  for (const auto& k : f.keypoints) {
    per_level[static_cast<std::size_t>(k.octave)]++;
    if (k.octave != 0) continue;
    ++level0;
    grid[std::min(3, int(k.pt.y * 4 / img.rows))][std::min(3, int(k.pt.x * 4 / img.cols))]++;
  }
  for (auto& row : grid)
    for (int c : row) EXPECT_GT(c, level0 / 16 / 3);
  for (int l = 0; l < 8; ++l) EXPECT_GT(per_level[static_cast<std::size_t>(l)], 0) << "level " << l;
}

TEST(OrbExtractor, DescriptorsSurviveRotation) {
  // Rotate by 90 degrees: the same physical corners must match, which requires the
  // orientation to rotate with the image.
  const cv::Mat img = TexturedImage({480, 480}, 2);
  cv::Mat rot;
  cv::rotate(img, rot, cv::ROTATE_90_CLOCKWISE);
  OrbExtractor orb;
  const OrbFeatures a = orb.extract(img), b = orb.extract(rot);
  cv::BFMatcher matcher(cv::NORM_HAMMING, true);
  std::vector<cv::DMatch> matches;
  matcher.match(a.descriptors, b.descriptors, matches);
  int good = 0, close = 0;
  for (const auto& m : matches) {
    if (m.distance > 50) continue;
    ++close;
    const cv::Point2f p = a.keypoints[static_cast<std::size_t>(m.queryIdx)].pt;
    const cv::Point2f expected(static_cast<float>(img.rows - 1) - p.y, p.x);  // clockwise rotation
    if (cv::norm(expected - b.keypoints[static_cast<std::size_t>(m.trainIdx)].pt) < 3.0) ++good;
  }
  EXPECT_GT(close, 300);
  EXPECT_GT(double(good) / close, 0.9);
}

TEST(OrbExtractor, OrientationTurnsWithTheImage) {
  // A bright blob to the right of the centre gives angle ~0; rotated below it, ~90 degrees.
  cv::Mat img(100, 100, CV_8U, cv::Scalar(0));
  cv::circle(img, {58, 50}, 4, cv::Scalar(255), cv::FILLED);
  cv::Mat down;
  cv::rotate(img, down, cv::ROTATE_90_CLOCKWISE);
  const float right = IntensityCentroidAngle(
      img, {50, 50}, {15, 15, 15, 15, 14, 14, 14, 13, 13, 12, 11, 10, 9, 8, 6, 3});
  const float below = IntensityCentroidAngle(
      down, {49, 50}, {15, 15, 15, 15, 14, 14, 14, 13, 13, 12, 11, 10, 9, 8, 6, 3});
  EXPECT_NEAR(right, 0.0f, 2.0f);
  EXPECT_NEAR(below, 90.0f, 2.0f);
}

TEST(OrbExtractor, PositionNoiseIsZeroMeanWithTheLevelScaledSigma) {
  const cv::Mat img = TexturedImage({640, 480}, 5);
  const OrbFeatures clean = OrbExtractor().extract(img);
  OrbSettings noisy_settings;
  noisy_settings.position_noise = 0.5;
  const OrbFeatures noisy = OrbExtractor(noisy_settings).extract(img);
  ASSERT_EQ(clean.keypoints.size(), noisy.keypoints.size());
  ASSERT_GT(clean.keypoints.size(), 500u);
  // The same corners in the same order, moved by noise of 0.5 px times 1.2^level.
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < clean.keypoints.size(); ++i) {
    ASSERT_EQ(clean.keypoints[i].octave, noisy.keypoints[i].octave);
    const double s = 0.5 * std::pow(1.2, clean.keypoints[i].octave);
    const double dx = (noisy.keypoints[i].pt.x - clean.keypoints[i].pt.x) / s;
    sum += dx;
    sum2 += dx * dx;
  }
  const double n = static_cast<double>(clean.keypoints.size());
  EXPECT_NEAR(sum / n, 0.0, 4.0 / std::sqrt(n));  // mean within 4 standard errors
  EXPECT_NEAR(std::sqrt(sum2 / n), 1.0, 0.1);
  EXPECT_EQ(cv::norm(clean.descriptors, noisy.descriptors, cv::NORM_HAMMING), 0)
      << "descriptors are computed before the noise";
}

TEST(DistributeQuadtree, KeepsStrongestAndSpreadsOut) {
  // A dense cluster in one corner and sparse corners elsewhere: the quadtree keeps the
  // sparse ones and only a few of the cluster.
  std::vector<cv::KeyPoint> corners;
  for (int i = 0; i < 200; ++i)
    corners.emplace_back(cv::Point2f(5.f + float(i % 10) * 0.5f, 5.f + float(i / 10) * 0.5f), 7.f,
                         -1.f, 100.f + float(i));
  for (int i = 0; i < 20; ++i)
    corners.emplace_back(cv::Point2f(50.f + float(i) * 20.f, 300.f), 7.f, -1.f, 1.f);
  const auto kept = DistributeQuadtree(corners, cv::Rect2f(0, 0, 480, 480), 40);
  EXPECT_LE(kept.size(), 40u);
  int sparse = 0;
  for (const auto& k : kept) sparse += k.pt.y > 200;
  // ORB-SLAM's quadtree stops splitting at the target count, so two neighbours may share a node.
  EXPECT_GE(sparse, 18);
  EXPECT_LE(int(kept.size()) - sparse, 22);
}

TEST(OrbExtractor, RealKittiFrameGivesFullCount) {
  HGI_REQUIRE_DATA(path, "kitti_frames/kitti06-12.png");
  const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
  const OrbFeatures f = OrbExtractor().extract(img);
  EXPECT_GT(f.keypoints.size(), 1800u);
}

TEST(HammingDistance, CountsDifferingBits) {
  uchar a[32] = {}, b[32] = {};
  b[0] = 0xFF;
  b[31] = 0x01;
  EXPECT_EQ(HammingDistance(a, b), 9);
  EXPECT_EQ(HammingDistance(a, a), 0);
}

}  // namespace
}  // namespace hgi::feature

namespace hgi::feature {
namespace {

// A blob at a known sub-pixel position, shrunk as the pyramid shrinks a level, is found back at
// its level-0 position through LevelToImage; the nominal scale alone misses by up to a pixel.
TEST(OrbExtractor, LevelCoordinatesMapBackToTheImage) {
  const cv::Size image(613, 185);
  const cv::Point2f truth(541.3f, 163.7f);
  cv::Mat img(image, CV_32F);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      img.at<float>(y, x) =
          std::exp(-((x - truth.x) * (x - truth.x) + (y - truth.y) * (y - truth.y)) / 18.0f);
  const OrbExtractor orb;
  for (std::size_t level = 1; level < orb.scaleFactors().size(); ++level) {
    const double s = orb.scaleFactors()[level];
    const cv::Size size(static_cast<int>(std::lround(image.width / s)),
                        static_cast<int>(std::lround(image.height / s)));
    cv::Mat small;
    cv::resize(img, small, size, 0, 0, cv::INTER_LINEAR);
    // Centroid of the blob at the level.
    double sw = 0, sx = 0, sy = 0;
    for (int y = 0; y < small.rows; ++y)
      for (int x = 0; x < small.cols; ++x) {
        const double w = small.at<float>(y, x);
        sw += w, sx += w * x, sy += w * y;
      }
    const cv::Point2f at_level(static_cast<float>(sx / sw), static_cast<float>(sy / sw));
    const cv::Point2f mapped = LevelToImage(at_level, image, size);
    EXPECT_LT(cv::norm(mapped - truth), 0.15) << "level " << level;
  }
}

}  // namespace
}  // namespace hgi::feature
