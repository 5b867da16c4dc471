#include <gtest/gtest.h>

#include <random>

#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/optimize/bundle_adjustment.h"
#include "hgi/slam/optimize/pose_optimizer.h"
#include "hgi/slam/testing/box_world.h"

namespace hgi::slam {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::shared_ptr<const CameraGeometry> Camera() {
  static const feature::OrbExtractor extractor;
  return CameraGeometry::Create(testing::TestCamera(), extractor);
}

struct Scene {
  std::vector<Eigen::Vector3d> points;
  std::vector<geometry::SE3> T_cw;  // camera poses
};

Scene MakeScene(int cameras, int points, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-4, 4), z(4, 12);
  Scene s;
  for (int i = 0; i < points; ++i) s.points.emplace_back(xy(rng), 0.6 * xy(rng), z(rng));
  for (int c = 0; c < cameras; ++c) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.02 * c, Eigen::Vector3d::UnitY()).toRotationMatrix();
    s.T_cw.push_back(geometry::SE3(R, Eigen::Vector3d(-0.3 * c, 0.02 * c, -0.1 * c)));
  }
  return s;
}

// A frame observing the scene points from T_cw with pixel noise; `outliers` of them moved.
Frame Observe(const Scene& s, const geometry::SE3& T_cw, double noise, double outlier_fraction,
              unsigned seed, std::vector<bool>* is_outlier) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, noise);
  std::uniform_real_distribution<double> u(0, 1);
  const auto cam = Camera();
  feature::OrbFeatures f;
  std::vector<bool> outlier;
  for (const auto& X : s.points) {
    const Eigen::Vector2d px = cam->project(T_cw * X);
    const bool bad = u(rng) < outlier_fraction;
    const Eigen::Vector2d obs = bad ? Eigen::Vector2d(px.x() + 40 + 40 * u(rng), px.y() - 30)
                                    : px + Eigen::Vector2d(n(rng), n(rng));
    f.keypoints.emplace_back(cv::Point2f(static_cast<float>(obs.x()), static_cast<float>(obs.y())),
                             31.0f, 0.f, 0.f, 0);
    outlier.push_back(bad);
  }
  f.descriptors = cv::Mat::zeros(static_cast<int>(f.keypoints.size()), 32, CV_8U);
  Frame frame(0, 0, f, cam);
  if (is_outlier) *is_outlier = outlier;
  return frame;
}

TEST(PoseOptimizer, RecoversAPerturbedPoseAndFlagsOutliers) {
  const Scene s = MakeScene(1, 300, 5);
  const geometry::SE3 truth = s.T_cw[0];
  std::vector<bool> is_outlier;
  Frame frame = Observe(s, truth, 0.5, 0.2, 9, &is_outlier);
  Map map;
  Frame anchor_frame = frame;
  anchor_frame.T_cw = truth;
  auto anchor = std::make_shared<KeyFrame>(0, anchor_frame);
  for (std::size_t i = 0; i < s.points.size(); ++i)
    frame.map_points[i] = std::make_shared<MapPoint>(i, s.points[i], anchor);
  Eigen::Matrix<double, 6, 1> xi;
  xi << 0.3, -0.2, 0.25, 4 * kDeg, -3 * kDeg, 2 * kDeg;
  frame.T_cw = geometry::SE3::Exp(xi) * truth;

  const int inliers = OptimizePose(frame);
  const geometry::SE3 error = *frame.T_cw * truth.inverse();
  EXPECT_LT(error.rotationAngle() / kDeg, 0.1);
  EXPECT_LT(error.translation().norm(), 0.01);
  int flagged_correctly = 0, true_outliers = 0;
  for (std::size_t i = 0; i < is_outlier.size(); ++i) {
    true_outliers += is_outlier[i];
    flagged_correctly += frame.outliers[i] == is_outlier[i];
  }
  EXPECT_GE(flagged_correctly, static_cast<int>(is_outlier.size()) - 3);
  EXPECT_NEAR(inliers, static_cast<int>(is_outlier.size()) - true_outliers, 5);
}

TEST(PoseOptimizer, TooFewMatchesLeaveThePoseAlone) {
  const Scene s = MakeScene(1, 2, 5);
  Frame frame = Observe(s, s.T_cw[0], 0, 0, 1, nullptr);
  frame.T_cw = geometry::SE3();
  EXPECT_EQ(OptimizePose(frame), 0);
}

TEST(BundleAdjustment, LocalBundleAdjustmentReducesErrorAndRemovesOutliers) {
  const Scene s = MakeScene(5, 400, 11);
  Map map;
  std::mt19937 rng(2);
  std::normal_distribution<double> pose_noise(0, 0.02), point_noise(0, 0.1);
  std::vector<std::shared_ptr<KeyFrame>> kfs;
  for (std::size_t c = 0; c < s.T_cw.size(); ++c) {
    Frame f =
        Observe(s, s.T_cw[c], 0.3, c == 4 ? 0.05 : 0.0, 20 + static_cast<unsigned>(c), nullptr);
    Eigen::Matrix<double, 6, 1> xi;
    for (int k = 0; k < 6; ++k) xi(k) = c == 0 ? 0.0 : pose_noise(rng);
    f.T_cw = geometry::SE3::Exp(xi) * s.T_cw[c];
    kfs.push_back(std::make_shared<KeyFrame>(map.newKeyFrameId(), f));
    map.addKeyFrame(kfs.back());
  }
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3d noisy =
        s.points[i] + Eigen::Vector3d(point_noise(rng), point_noise(rng), point_noise(rng));
    auto p = std::make_shared<MapPoint>(map.newMapPointId(), noisy, kfs[0]);
    for (auto& kf : kfs) {
      kf->addMapPoint(p, i);
      p->addObservation(kf, i);
    }
    p->updateNormalAndDepth();
    map.addMapPoint(p);
  }
  for (auto& kf : kfs) kf->updateConnections();
  // RMS reprojection error (pixels) over the observations the map still holds.
  const auto reprojection_rms = [&] {
    double sum = 0;
    int n = 0;
    for (const auto& p : map.mapPoints()) {
      for (const auto& [kf, index] : p->observations()) {
        const cv::KeyPoint& kp = kf->keypoints[index];
        sum += (kf->camera->project(kf->pose() * p->position()) - Eigen::Vector2d(kp.pt.x, kp.pt.y))
                   .squaredNorm();
        ++n;
      }
    }
    return std::sqrt(sum / n);
  };
  const double before = reprojection_rms();
  const auto stats = LocalBundleAdjustment(kfs[4], map, nullptr);
  EXPECT_EQ(stats.local_keyframes, 5);
  EXPECT_GT(stats.outliers_removed, 5);  // the moved observations of the last keyframe
  const double after = reprojection_rms();
  std::printf("reprojection RMS %.2f px before, %.3f px after; %d outliers removed\n", before,
              after, stats.outliers_removed);
  EXPECT_LT(after, 0.6);  // the 0.3-pixel noise, up to the remaining gauge
  EXPECT_LT(after, 0.1 * before);
}

}  // namespace
}  // namespace hgi::slam
