#include <gtest/gtest.h>

#include <random>

#include <opencv2/imgproc.hpp>

#include "hgi/geometry/camera.h"
#include "hgi/geometry/se3.h"

namespace hgi::geometry {
namespace {

SE3 RandomPose(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Matrix<double, 6, 1> xi;
  for (int i = 0; i < 6; ++i) xi[i] = n(rng);
  return SE3::Exp(xi);
}

TEST(SE3, ExpLogRoundTrip) {
  std::mt19937 rng(1);
  for (int k = 0; k < 50; ++k) {
    const SE3 T = RandomPose(rng);
    const SE3 U = SE3::Exp(T.Log());
    EXPECT_LT((T.matrix() - U.matrix()).norm(), 1e-9);
  }
}

TEST(SE3, InverseAndComposition) {
  std::mt19937 rng(2);
  const SE3 A = RandomPose(rng), B = RandomPose(rng);
  EXPECT_LT(((A * A.inverse()).matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  EXPECT_LT(((A * B).matrix() - A.matrix() * B.matrix()).norm(), 1e-12);
  const Eigen::Vector3d p(1, -2, 3);
  EXPECT_LT(((A * B) * p - A * (B * p)).norm(), 1e-12);
}

TEST(SE3, RotationAngle) {
  const SE3 T(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
              Eigen::Vector3d::Zero());
  EXPECT_NEAR(T.rotationAngle(), 0.3, 1e-9);
}

TEST(Sim3, InverseTransformsBack) {
  const Sim3 S(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY())), Eigen::Vector3d(1, 2, 3), 2.5);
  const Eigen::Vector3d p(0.5, -1, 4);
  EXPECT_LT((S.inverse() * (S * p) - p).norm(), 1e-12);
  EXPECT_LT(((S * S.inverse()).matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  EXPECT_LT((S.matrix() * p.homogeneous() - (S * p).homogeneous()).norm(), 1e-12);
}

PinholeCamera EurocLikeCamera() {
  PinholeCamera c;
  c.width = 752;
  c.height = 480;
  c.fx = 458.654;
  c.fy = 457.296;
  c.cx = 367.215;
  c.cy = 248.375;
  c.distortion = DistortionModel::kRadialTangential;
  c.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0};
  return c;
}

TEST(PinholeCamera, ProjectThenUndistortRecoversIdealPixel) {
  for (const auto model : {DistortionModel::kRadialTangential, DistortionModel::kEquidistant}) {
    PinholeCamera cam = EurocLikeCamera();
    cam.distortion = model;
    if (model == DistortionModel::kEquidistant) cam.coeffs = {0.01, -0.005, 0.001, 0.0, 0};
    const PinholeCamera ideal = cam.undistorted();
    for (double x : {-0.5, 0.0, 0.3}) {
      for (double y : {-0.3, 0.1, 0.4}) {
        const Eigen::Vector3d p(x, y, 1.0);
        Eigen::Vector2d distorted, undistorted;
        ASSERT_TRUE(cam.project(p, &distorted));
        ASSERT_TRUE(ideal.project(p, &undistorted));
        const auto back = cam.undistortPoints({cv::Point2f(float(distorted.x()), float(distorted.y()))});
        EXPECT_NEAR(back[0].x, undistorted.x(), 0.05) << ToString(model);
        EXPECT_NEAR(back[0].y, undistorted.y(), 0.05) << ToString(model);
      }
    }
  }
}

TEST(PinholeCamera, BehindCameraIsRejected) {
  Eigen::Vector2d px;
  EXPECT_FALSE(EurocLikeCamera().project(Eigen::Vector3d(0, 0, -1), &px));
}

TEST(PinholeCamera, ScaledKeepsPixelCentres) {
  PinholeCamera c = EurocLikeCamera().undistorted();
  const PinholeCamera h = c.scaled(0.5);
  EXPECT_EQ(h.width, 376);
  EXPECT_EQ(h.height, 240);
  Eigen::Vector2d a, b;
  const Eigen::Vector3d p(0.2, -0.1, 1.0);
  c.project(p, &a);
  h.project(p, &b);
  EXPECT_NEAR((a.x() + 0.5) * 0.5 - 0.5, b.x(), 1e-9);
  EXPECT_NEAR((a.y() + 0.5) * 0.5 - 0.5, b.y(), 1e-9);
}

TEST(UndistortionMap, StraightensDistortedLine) {
  // A straight line in the world, imaged with strong radial distortion, must be straight
  // again after undistortion: fit a line to its dark pixels in each column.
  PinholeCamera cam = EurocLikeCamera();
  cv::Mat img(cam.height, cam.width, CV_8U, cv::Scalar(255));
  for (double x = -0.7; x <= 0.7; x += 0.0005) {
    Eigen::Vector2d px;
    cam.project(Eigen::Vector3d(x, 0.4, 1.0), &px);
    const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
    if (u >= 0 && u < cam.width && v >= 0 && v < cam.height) cv::circle(img, {u, v}, 1, cv::Scalar(0), -1);
  }
  const cv::Mat und = UndistortionMap(cam).apply(img);
  Eigen::Vector2d ideal;
  cam.undistorted().project(Eigen::Vector3d(0, 0.4, 1.0), &ideal);
  int checked = 0;
  for (int u = 100; u < cam.width - 100; u += 20) {
    double sum = 0, cnt = 0;
    for (int v = 0; v < cam.height; ++v)
      if (und.at<uchar>(v, u) < 128) sum += v, cnt += 1;
    if (cnt == 0) continue;
    EXPECT_NEAR(sum / cnt, ideal.y(), 1.5) << "column " << u;
    ++checked;
  }
  EXPECT_GT(checked, 15);
}

}  // namespace
}  // namespace hgi::geometry
