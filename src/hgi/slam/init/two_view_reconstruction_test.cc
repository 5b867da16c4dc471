#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "hgi/io/frame_source.h"
#include "hgi/io/kitti_calib.h"
#include "hgi/io/trajectory.h"
#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/init/map_initializer.h"
#include "hgi/slam/init/triangulation.h"
#include "hgi/slam/init/two_view_reconstruction.h"
#include "hgi/slam/match/orb_matcher.h"
#include "hgi/slam/place/descriptor_place_recognizer.h"
#include "hgi/slam/system.h"
#include "hgi/slam/testing/box_world.h"
#include "test_data.h"

namespace hgi::slam {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kMaxAttempts = 5;

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

struct PairResult {
  TwoViewResult result;
  int matches = 0;
};

// Extracts, matches (initialisation search) and reconstructs two images.
PairResult Reconstruct(const cv::Mat& img1, const cv::Mat& img2, const geometry::PinholeCamera& cam,
                       InitializerSettings settings = {}) {
  const feature::OrbExtractor extractor;
  const auto geometry = CameraGeometry::Create(cam, extractor);
  const Frame f1(0, 0, extractor.extract(img1), geometry);
  const Frame f2(1, 0.1, extractor.extract(img2), geometry);
  std::vector<cv::Point2f> prev;
  for (const auto& k : f1.keypoints) prev.push_back(k.pt);
  std::vector<int> matches;
  PairResult out;
  out.matches = OrbMatcher(settings.match_nn_ratio, true)
                    .searchForInitialization(f1, f2, &prev, &matches, settings.match_window);
  out.result = TwoViewReconstruction(geometry->pinhole.K(), settings)
                   .reconstruct(f1.keypoints, f2.keypoints, matches);
  return out;
}

TEST(Triangulation, LinearTriangulationIsExactWithoutNoise) {
  Eigen::Matrix<double, 3, 4> P1 = Eigen::Matrix<double, 3, 4>::Identity();
  const geometry::SE3 T(Eigen::Matrix3d(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY())),
                        Eigen::Vector3d(-0.5, 0.1, 0));
  const Eigen::Matrix<double, 3, 4> P2 = T.matrix3x4();
  for (const Eigen::Vector3d& X :
       {Eigen::Vector3d(0.3, -0.2, 4), Eigen::Vector3d(-2, 1, 12), Eigen::Vector3d(0, 0, 1)}) {
    const Eigen::Vector2d x1 = X.hnormalized();
    const Eigen::Vector2d x2 = (T * X).hnormalized();
    EXPECT_LT((TriangulateLinear(P1, P2, x1, x2) - X).norm(), 1e-9);
  }
}

TEST(TwoViewReconstruction, EssentialAndHomographyDecompositionContainTheTrueMotion) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t = Eigen::Vector3d(0.8, 0.1, 0.3).normalized();
  Eigen::Matrix3d R1, R2;
  Eigen::Vector3d tt;
  DecomposeEssential(geometry::Hat(t) * R, &R1, &R2, &tt);
  const bool rotation_found = (R1 - R).norm() < 1e-9 || (R2 - R).norm() < 1e-9;
  EXPECT_TRUE(rotation_found);
  EXPECT_NEAR(std::abs(tt.dot(t)), 1.0, 1e-9);
  // Plane n^T X = d seen by both cameras: H = K (R + t n^T / d) K^-1.
  Eigen::Matrix3d K;
  K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  const Eigen::Vector3d n = Eigen::Vector3d(0.1, -0.2, 1).normalized();
  const Eigen::Matrix3d H = K * (R + 0.4 * t * n.transpose() / 5.0) * K.inverse();
  bool found = false;
  for (const auto& m : DecomposeHomography(H, K))
    if ((m.R - R).norm() < 1e-6 && m.t.dot(t) > 1 - 1e-6) found = true;
  EXPECT_TRUE(found);
}

TEST(TwoViewReconstruction, ProjectionToEssentialKeepsMotionsAndMendsOthers) {
  Eigen::Matrix3d K;
  K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  const Eigen::Matrix3d K_inv = K.inverse();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.03, Eigen::Vector3d(0.1, 1, 0.2).normalized()).toRotationMatrix();
  const Eigen::Vector3d t = Eigen::Vector3d(0.1, 0.02, 1).normalized();
  const Eigen::Matrix3d E = geometry::Hat(t) * R;
  const Eigen::Matrix3d F = K_inv.transpose() * E * K_inv;
  const auto same_up_to_scale = [](const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
    const Eigen::Matrix3d an = a / a.norm(), bn = b / b.norm();
    return std::min((an - bn).norm(), (an + bn).norm());
  };
  // A camera motion's fundamental matrix is its own projection.
  EXPECT_LT(same_up_to_scale(ProjectToEssential(F, K), F), 1e-9);
  // Singular values 1 and 0.9 (the 0.86-0.95 of k07s2004's small baselines) become equal; the
  // singular vectors, hence the decomposed motion, stay.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d E_off =
      svd.matrixU() * Eigen::Vector3d(1.0, 0.9, 0).asDiagonal() * svd.matrixV().transpose();
  const Eigen::Matrix3d F_off = K_inv.transpose() * E_off * K_inv;
  const Eigen::Matrix3d mended = K.transpose() * ProjectToEssential(F_off, K) * K;
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(mended).singularValues();
  EXPECT_NEAR(sv(1) / sv(0), 1.0, 1e-9);
  EXPECT_NEAR(sv(2) / sv(0), 0.0, 1e-9);
  EXPECT_LT(same_up_to_scale(mended, E), 1e-9);
}

// Runs the map initialiser on two images: matching, two-view reconstruction, map creation and
// full bundle adjustment. Returns T_21 as estimated (translation up to scale).
std::optional<geometry::SE3> Initialize(const cv::Mat& img1, const cv::Mat& img2,
                                        const geometry::PinholeCamera& cam,
                                        const InitializerSettings& settings, std::string* status,
                                        const feature::OrbSettings& orb = {}) {
  const feature::OrbExtractor extractor(orb);
  const auto geometry = CameraGeometry::Create(cam, extractor);
  Frame f1(0, 0, extractor.extract(img1), geometry);
  Frame f2(1, 0.1, extractor.extract(img2), geometry);
  Map map;
  DescriptorPlaceRecognizer place;
  MapInitializer initializer(settings, MatcherSettings{}, BundleAdjustmentSettings{});
  initializer.process(f1, map, place);
  // The initialiser retries on every new frame; here the second view is shown again.
  InitializationOutcome out;
  for (int attempt = 0; attempt < kMaxAttempts && !out.initialized; ++attempt) {
    Frame again = f2;
    out = initializer.process(again, map, place);
  }
  *status = out.status;
  if (!out.initialized) return std::nullopt;
  return out.second->pose() * out.first->inversePose();
}

double RotationErrorDeg(const geometry::SE3& estimate, const geometry::SE3& truth) {
  return geometry::SE3(estimate.rotationMatrix().transpose() * truth.rotationMatrix(),
                       Eigen::Vector3d::Zero())
             .rotationAngle() /
         kDeg;
}

TEST(TwoViewReconstruction, RecoversKnownMotionOnARenderedPair) {
  const testing::BoxWorld world;
  const auto cam = testing::TestCamera();
  const geometry::SE3 T_w1(Eigen::Matrix3d(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY())),
                           Eigen::Vector3d(0, 0, 2));
  const geometry::SE3 T_12(
      Eigen::Matrix3d(Eigen::AngleAxisd(2.0 * kDeg, Eigen::Vector3d(0.1, 1, 0.2).normalized())),
      Eigen::Vector3d(0.6, 0.05, 0.2));
  const geometry::SE3 T_w2 = T_w1 * T_12;
  const cv::Mat img1 = world.render(cam, T_w1), img2 = world.render(cam, T_w2);
  const geometry::SE3 T_21 = T_w2.inverse() * T_w1;

  // The two-view reconstruction alone (before bundle adjustment).
  const PairResult r = Reconstruct(img1, img2, cam);
  ASSERT_TRUE(r.result.success) << r.result.reason << " (" << r.matches << " matches, parallax "
                                << r.result.parallax_deg << ")";
  EXPECT_LT(RotationErrorDeg(geometry::SE3(r.result.R21, r.result.t21), T_21), 1.0);
  EXPECT_LT(AngleBetween(r.result.t21, T_21.translation()), 5.0);
  EXPECT_GT(r.result.good_points, 100);

  // The initialiser: reconstruction, then the two-view map refined by bundle adjustment.
  std::string status;
  const auto T = Initialize(img1, img2, cam, InitializerSettings{}, &status);
  ASSERT_TRUE(T.has_value()) << status;
  const double rotation_error = RotationErrorDeg(*T, T_21);
  const double direction_error = AngleBetween(T->translation(), T_21.translation());
  std::printf("rendered pair: %s; rotation error %.3f deg, translation direction error %.3f deg\n",
              status.c_str(), rotation_error, direction_error);
  EXPECT_LT(rotation_error, 1.0);
  EXPECT_LT(direction_error, 2.0);
}

TEST(TwoViewReconstruction, RecoversKittiMotionBetweenFrames1And12) {
  HGI_REQUIRE_DATA(frame1, "kitti_frames/kitti06-01.png");
  HGI_REQUIRE_DATA(frame12, "kitti_frames/kitti06-12.png");
  HGI_REQUIRE_DATA(calib, "kitti/calib/06.txt");
  HGI_REQUIRE_DATA(poses, "kitti/poses/06.txt");
  const cv::Mat img1 = cv::imread(frame1, cv::IMREAD_GRAYSCALE),
                img12 = cv::imread(frame12, cv::IMREAD_GRAYSCALE);
  geometry::PinholeCamera cam = io::ReadKittiCalibration(calib).leftCamera();
  cam.width = img1.cols;
  cam.height = img1.rows;
  const io::Trajectory gt = io::ReadKittiPoses(poses);
  const geometry::SE3 T_21 = gt.poses[12].pose.inverse() * gt.poses[1].pose;
  // 13 m apart, beyond what the settings for consecutive frames are made for: features change
  // pyramid level (exhaustive search instead of the level-0 window), about half the matches
  // are wrong (more RANSAC sets) and fewer points are shared (lower count thresholds).
  InitializerSettings settings;
  settings.exhaustive_matching = true;
  settings.exhaustive_nn_ratio = 0.85f;
  settings.ransac_iterations = 4000;
  settings.min_matches = 50;
  settings.min_tracked_after_ba = 50;
  feature::OrbSettings orb;
  orb.num_features = 4000;
  std::string status;
  const auto T = Initialize(img1, img12, cam, settings, &status, orb);
  ASSERT_TRUE(T.has_value()) << status;
  const double rotation_error = RotationErrorDeg(*T, T_21);
  const double direction_error = AngleBetween(T->translation(), T_21.translation());
  std::printf(
      "KITTI 06 frames 1-12: %s; rotation error %.3f deg, translation direction error %.3f deg\n",
      status.c_str(), rotation_error, direction_error);
  EXPECT_LT(rotation_error, 1.0);
  EXPECT_LT(direction_error, 3.0);
}

TEST(TwoViewReconstruction, RecoversKittiMotionBetweenConsecutiveFrames) {
  HGI_REQUIRE_DATA(frame12, "kitti_frames/kitti06-12.png");
  HGI_REQUIRE_DATA(frame13, "kitti_frames/kitti06-13.png");
  HGI_REQUIRE_DATA(calib, "kitti/calib/06.txt");
  HGI_REQUIRE_DATA(poses, "kitti/poses/06.txt");
  const cv::Mat img12 = cv::imread(frame12, cv::IMREAD_GRAYSCALE),
                img13 = cv::imread(frame13, cv::IMREAD_GRAYSCALE);
  geometry::PinholeCamera cam = io::ReadKittiCalibration(calib).leftCamera();
  cam.width = img12.cols;
  cam.height = img12.rows;
  const io::Trajectory gt = io::ReadKittiPoses(poses);
  const geometry::SE3 T_21 = gt.poses[13].pose.inverse() * gt.poses[12].pose;
  InitializerSettings settings;
  settings.exhaustive_matching = true;  // 1.2 m forward: the level-0 window finds 85 matches
  std::string status;
  const auto T = Initialize(img12, img13, cam, settings, &status);
  ASSERT_TRUE(T.has_value()) << status;
  std::printf(
      "KITTI 06 frames 12-13: %s; rotation error %.3f deg, translation direction error %.3f deg\n",
      status.c_str(), RotationErrorDeg(*T, T_21),
      AngleBetween(T->translation(), T_21.translation()));
  EXPECT_LT(RotationErrorDeg(*T, T_21), 0.5);
  EXPECT_LT(AngleBetween(T->translation(), T_21.translation()), 2.0);
}

TEST(TwoViewReconstruction, StaticEurocCameraNeverInitialises) {
  HGI_REQUIRE_DATA(euroc, "euroc_v101_micro");
  auto source = io::OpenFrameSource(euroc);
  auto camera = source->camera();
  ASSERT_TRUE(camera.has_value());
  const cv::Size size = source->imageSize();
  camera->width = size.width;
  camera->height = size.height;
  System system(*camera, SlamSettings{}, SystemOptions{true});
  int attempts = 0;
  for (std::size_t i = 0; i < source->size(); ++i) {
    const io::Frame f = source->read(i);
    const FrameRecord r = system.track(f.image, f.timestamp);
    EXPECT_EQ(r.state, TrackingState::kNotInitialized) << "frame " << i << ": " << r.status;
    if (r.status.find("H ratio") != std::string::npos) ++attempts;
  }
  EXPECT_GT(attempts, 0) << "the initialiser never got to try a reconstruction";
  EXPECT_EQ(system.map().numKeyFrames(), 0u);
}

}  // namespace
}  // namespace hgi::slam
