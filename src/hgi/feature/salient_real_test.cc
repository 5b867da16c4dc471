// Salient features on real frames: descriptors of one scene point in consecutive frames are
// closer than descriptors of unrelated points. Skips without $HGI_DATA.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "feature_test_data.h"
#include "hgi/feature/matching.h"
#include "hgi/feature/saliency_model.h"
#include "hgi/feature/salient_descriptor.h"
#include "hgi/feature/salient_keypoints.h"
#include "hgi/feature/superpoint.h"

namespace hgi::feature {
namespace {

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Median L2 distance between row i of `a` and row i of `b`, and between row i of `a` and a
// random other row of `b`.
std::pair<double, double> SameAndRandomDistances(const cv::Mat& a, const cv::Mat& b) {
  std::vector<double> same, random;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, b.rows - 1);
  for (int i = 0; i < a.rows; ++i) {
    same.push_back(cv::norm(a.row(i), b.row(i), cv::NORM_L2));
    int j = pick(rng);
    while (j == i) j = pick(rng);
    random.push_back(cv::norm(a.row(i), b.row(j), cv::NORM_L2));
  }
  return {Median(same), Median(random)};
}

TEST(SalientReal, StaticEurocPointsKeepTheirDescriptorUpToSensorNoise) {
  HGI_REQUIRE_DATA(dir, "euroc_v101_micro/mav0/cam0/data");
  const cv::Mat a = cv::imread(dir + "/1403715273262142976.png", cv::IMREAD_GRAYSCALE);
  const cv::Mat b = cv::imread(dir + "/1403715273312143104.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(a.empty() || b.empty());
  const auto keypoints =
      DetectSalientKeypoints(a, SpectralResidualSaliency().compute(a), {}).keypoints;
  ASSERT_GT(keypoints.size(), 500u);
  std::vector<int> kept_a, kept_b;
  const cv::Mat da = ComputeSalientDescriptors(a, keypoints, {}, &kept_a);
  const cv::Mat db = ComputeSalientDescriptors(b, keypoints, {}, &kept_b);
  ASSERT_EQ(kept_a, kept_b);
  const auto [same, random] = SameAndRandomDistances(da, db);
  std::cout << "[salient] EuRoC static pair, " << da.rows
            << " points: median descriptor distance same point " << same << ", random point "
            << random << "\n";
  EXPECT_LT(same, 0.5 * random);
}

TEST(SalientReal, ConsecutiveKittiFramesKeepTheDescriptorOfAScenePoint) {
  // Correspondences 12 -> 13 from SIFT matches that fit a RANSAC fundamental matrix (1 px).
  HGI_REQUIRE_DATA(frame12, test_data::KittiFramePath(12));
  HGI_REQUIRE_DATA(frame13, test_data::KittiFramePath(13));
  const cv::Mat a = cv::imread(frame12, cv::IMREAD_GRAYSCALE),
                b = cv::imread(frame13, cv::IMREAD_GRAYSCALE);
  SiftExtractor sift(SuperPointPostprocessSettings{}.max_keypoints);
  const auto fa = sift.extract(a), fb = sift.extract(b);
  const auto matches = MutualNearestNeighbours(fa.descriptors, fb.descriptors);
  std::vector<cv::Point2f> pa, pb;
  for (const auto& m : matches) {
    pa.push_back(fa.keypoints[m.queryIdx].pt);
    pb.push_back(fb.keypoints[m.trainIdx].pt);
  }
  std::vector<uchar> inlier;
  cv::findFundamentalMat(pa, pb, cv::FM_RANSAC, 1.0, 0.999, inlier);
  std::vector<cv::KeyPoint> ka, kb;
  for (std::size_t i = 0; i < inlier.size(); ++i) {
    if (!inlier[i] || !SalientDescriptorFits(pa[i], a.size()) ||
        !SalientDescriptorFits(pb[i], b.size()))
      continue;
    ka.emplace_back(pa[i], 8.f);
    kb.emplace_back(pb[i], 8.f);
  }
  ASSERT_GT(ka.size(), 100u);
  const cv::Mat da = ComputeSalientDescriptors(a, ka, {}),
                db = ComputeSalientDescriptors(b, kb, {});
  ASSERT_EQ(da.rows, db.rows);
  const auto [same, random] = SameAndRandomDistances(da, db);
  std::cout << "[salient] KITTI 06 12-13, " << da.rows
            << " verified points: median descriptor distance same point " << same
            << ", random point " << random << "\n";
  EXPECT_LT(same, 0.8 * random);
}

}  // namespace
}  // namespace hgi::feature
