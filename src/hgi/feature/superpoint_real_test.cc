// SuperPoint (and the SIFT fallback) on real images: KITTI 06 frames with ground-truth poses,
// the churchill homography pairs and static EuRoC frames. Skips without $HGI_DATA/$HGI_MODELS.
// The figures printed here are quoted in docs/FEATURES.md.

#include <gtest/gtest.h>

#include <map>
#include <memory>

#include <opencv2/imgcodecs.hpp>

#include "feature_test_data.h"
#include "hgi/feature/matching.h"
#include "hgi/feature/superpoint.h"

namespace hgi::feature {
namespace {

// Epipolar and homography tolerances. Keypoints come from the working resolution, so the
// epipolar tolerance is one working-resolution pixel mapped to the image; the homography one
// is "a few pixels" (the data set's README).
constexpr double kEpipolarWorkingPx = 1.0;
constexpr double kHomographyPx = 3.0;

// Features per image, computed once per test binary so that SuperPoint runs stay few.
class Features {
 public:
  static Features& Get() {
    static Features instance;
    return instance;
  }
  const GeometricFeatures& superpoint(const std::string& path) {
    return Extract(path, sp_cache_, true);
  }
  const GeometricFeatures& sift(const std::string& path) {
    return Extract(path, sift_cache_, false);
  }
  void setModel(const std::string& model) {
    if (!superpoint_)
      superpoint_ = std::make_unique<SuperPointDnnExtractor>(model, SuperPointSettings{});
  }
  /// Image pixels per working-resolution pixel for an image of this width.
  double scale(int image_width) const {
    return double(image_width) /
           SuperPointWorkingSize({image_width, image_width}, SuperPointSettings{}.width).width;
  }

 private:
  const GeometricFeatures& Extract(const std::string& path,
                                   std::map<std::string, GeometricFeatures>& cache,
                                   bool use_superpoint) {
    auto it = cache.find(path);
    if (it != cache.end()) return it->second;
    const cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(gray.empty()) << path;
    return cache[path] = use_superpoint ? superpoint_->extract(gray) : sift_.extract(gray);
  }
  std::unique_ptr<SuperPointDnnExtractor> superpoint_;
  SiftExtractor sift_{SuperPointPostprocessSettings{}.max_keypoints};
  std::map<std::string, GeometricFeatures> sp_cache_, sift_cache_;
};

// Hundreds of keypoints inside the 1226x370 image, each with a unit 256-d descriptor.
void ExpectKittiKeypoints(const GeometricFeatures& f, const std::string& name) {
  std::cout << "[superpoint] " << name << ": " << f.size() << " keypoints\n";
  EXPECT_GE(f.size(), 200u) << name;
  EXPECT_LE(f.size(), 1000u) << name;
  EXPECT_EQ(f.descriptors.cols, 256);
  for (const auto& kp : f.keypoints) {
    ASSERT_GE(kp.pt.x, 0);
    ASSERT_LT(kp.pt.x, 1226);
    ASSERT_GE(kp.pt.y, 0);
    ASSERT_LT(kp.pt.y, 370);
  }
  for (int r = 0; r < f.descriptors.rows; r += 50)
    EXPECT_NEAR(cv::norm(f.descriptors.row(r)), 1.0, 1e-5);
}

TEST(SuperPointReal, ConsecutiveKittiFramesMatchWithAFundamentalMatrix) {
  HGI_REQUIRE_MODEL(model, "superpoint_v1.onnx");
  HGI_REQUIRE_DATA(data, "kitti");
  HGI_REQUIRE_DATA(frame12, test_data::KittiFramePath(12));
  HGI_REQUIRE_DATA(frame13, test_data::KittiFramePath(13));
  Features::Get().setModel(model);
  const auto& a = Features::Get().superpoint(frame12);
  const auto& b = Features::Get().superpoint(frame13);
  ExpectKittiKeypoints(a, "kitti06-12");
  ExpectKittiKeypoints(b, "kitti06-13");
  const auto matches = MutualNearestNeighbours(a.descriptors, b.descriptors);
  const double threshold = kEpipolarWorkingPx * Features::Get().scale(1226);
  const EpipolarCheck ransac = FundamentalInliers(a.keypoints, b.keypoints, matches, threshold);
  const EpipolarCheck truth = EpipolarConsistent(
      a.keypoints, b.keypoints, matches, test_data::KittiFundamental(data, 12, 13), threshold);
  std::cout << "[superpoint] KITTI 06 12-13: " << matches.size()
            << " mutual matches, RANSAC-F inliers " << ransac.inliers << " (" << ransac.ratio()
            << "), ground-truth-F consistent " << truth.inliers << " (" << truth.ratio()
            << "), threshold " << threshold << " px\n";
  EXPECT_GE(matches.size(), 100u);
  EXPECT_GT(ransac.ratio(), 0.6);
  EXPECT_GT(truth.ratio(), 0.6);
}

TEST(SuperPointReal, FramesThirteenMetresApartStillMatch) {
  HGI_REQUIRE_MODEL(model, "superpoint_v1.onnx");
  HGI_REQUIRE_DATA(data, "kitti");
  HGI_REQUIRE_DATA(frame1, test_data::KittiFramePath(1));
  HGI_REQUIRE_DATA(frame12, test_data::KittiFramePath(12));
  Features::Get().setModel(model);
  const auto& a = Features::Get().superpoint(frame1);
  const auto& b = Features::Get().superpoint(frame12);
  ExpectKittiKeypoints(a, "kitti06-01");
  const auto matches = MutualNearestNeighbours(a.descriptors, b.descriptors);
  const cv::Matx33d F = test_data::KittiFundamental(data, 1, 12);
  // 13.1 m of forward motion scales the scene up to about 2x: allow two working pixels.
  const double threshold = 2 * kEpipolarWorkingPx * Features::Get().scale(1226);
  const EpipolarCheck truth = EpipolarConsistent(a.keypoints, b.keypoints, matches, F, threshold);
  const EpipolarCheck ransac = FundamentalInliers(a.keypoints, b.keypoints, matches, threshold);
  const auto& sa = Features::Get().sift(frame1);
  const auto& sb = Features::Get().sift(frame12);
  const EpipolarCheck sift =
      EpipolarConsistent(sa.keypoints, sb.keypoints,
                         MutualNearestNeighbours(sa.descriptors, sb.descriptors), F, threshold);
  std::cout << "[superpoint] KITTI 06 1-12: " << matches.size()
            << " mutual matches, ground-truth-F consistent " << truth.inliers << " ("
            << truth.ratio() << "), RANSAC-F inliers " << ransac.inliers << " (" << ransac.ratio()
            << "), threshold " << threshold << " px; SIFT: " << sift.matches << " matches, "
            << sift.inliers << " consistent (" << sift.ratio() << ")\n";
  // A random pair lies within the two epipolar bands with probability of a few percent.
  EXPECT_GE(truth.inliers, 20);
  EXPECT_GT(truth.ratio(), 0.2);
}

TEST(SuperPointReal, ChurchillHomographyConsistencyBesideSift) {
  HGI_REQUIRE_MODEL(model, "superpoint_v1.onnx");
  HGI_REQUIRE_DATA(dir, "homography/churchill");
  Features::Get().setModel(model);
  const std::string base = dir + "/1.ppm";
  for (int k : {2, 4}) {
    const std::string other = dir + "/" + std::to_string(k) + ".ppm";
    const cv::Matx33d H = test_data::ChurchillHomography(dir, k);
    const auto& a = Features::Get().superpoint(base);
    const auto& b = Features::Get().superpoint(other);
    const EpipolarCheck sp = HomographyConsistent(
        a.keypoints, b.keypoints, MutualNearestNeighbours(a.descriptors, b.descriptors), H,
        kHomographyPx);
    const auto& sa = Features::Get().sift(base);
    const auto& sb = Features::Get().sift(other);
    const EpipolarCheck sift = HomographyConsistent(
        sa.keypoints, sb.keypoints, MutualNearestNeighbours(sa.descriptors, sb.descriptors), H,
        kHomographyPx);
    std::cout << "[superpoint] churchill 1-" << k << ": SuperPoint " << sp.inliers << "/"
              << sp.matches << " (" << sp.ratio() << ") vs SIFT " << sift.inliers << "/"
              << sift.matches << " (" << sift.ratio() << ") mutual matches within " << kHomographyPx
              << " px of H\n";
    EXPECT_GT(sp.ratio(), 0.4) << "pair 1-" << k;
    EXPECT_GT(sift.ratio(), 0.4) << "pair 1-" << k;
  }
}

TEST(SuperPointReal, StaticEurocFramesRepeatUpToSensorNoise) {
  // The camera is at rest: matches between consecutive frames must not move.
  HGI_REQUIRE_MODEL(model, "superpoint_v1.onnx");
  HGI_REQUIRE_DATA(dir, "euroc_v101_micro/mav0/cam0/data");
  Features::Get().setModel(model);
  const auto& a = Features::Get().superpoint(dir + "/1403715273262142976.png");
  const auto& b = Features::Get().superpoint(dir + "/1403715273312143104.png");
  const auto matches = MutualNearestNeighbours(a.descriptors, b.descriptors);
  const double one_working_px = Features::Get().scale(752);
  int still = 0;
  for (const auto& m : matches)
    if (cv::norm(a.keypoints[m.queryIdx].pt - b.keypoints[m.trainIdx].pt) <= one_working_px)
      ++still;
  std::cout << "[superpoint] EuRoC static pair: " << a.size() << "/" << b.size() << " keypoints, "
            << matches.size() << " mutual matches, " << still << " within one working pixel\n";
  EXPECT_GT(matches.size(), 0.8 * std::min(a.size(), b.size()));
  EXPECT_GT(still, 0.9 * static_cast<double>(matches.size()));
}

}  // namespace
}  // namespace hgi::feature
