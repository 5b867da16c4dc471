#include "hgi/sim/rasterizer.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "hgi/sim/random.h"
#include "hgi/sim/source.h"

namespace hgi::sim {
namespace {

/// A dark square wall of side `size` metres centred on `centre`, facing `normal`, with a
/// bright dot of `dot` metres diameter at its centre.
void AddTarget(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, double size,
               int texture, std::vector<Triangle>* out) {
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d side = kDown.cross(n).normalized();
  AddWall(centre - side * (size / 2), centre + side * (size / 2), centre.y() + size / 2,
          centre.y() - size / 2, n, UvRect{}, texture, Lighting{Eigen::Vector3d::UnitX(), 1.0, 0.0},
          out);
}

cv::Mat DotTexture(int size, int dot_radius) {
  cv::Mat t(size, size, CV_8UC1, cv::Scalar(10));
  // A square of texels centred on the corner between the four middle texels.
  cv::rectangle(
      t, cv::Rect(size / 2 - dot_radius, size / 2 - dot_radius, 2 * dot_radius, 2 * dot_radius),
      cv::Scalar(250), cv::FILLED);
  return t;
}

/// Centroid of the intensity above `threshold` (the dark wall's level).
bool BrightCentroid(const cv::Mat& img, float threshold, Eigen::Vector2d* c) {
  double sx = 0, sy = 0, sw = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const float v = img.at<float>(y, x) - threshold;
      if (v <= 0) continue;
      sx += v * x;
      sy += v * y;
      sw += v;
    }
  if (sw <= 0) return false;
  *c = Eigen::Vector2d(sx / sw, sy / sw);
  return true;
}

RasterSettings NoHaze() {
  RasterSettings s;
  s.fog_distance = 1e9;
  s.haze_gray = 0;
  s.sky_zenith_gray = 0;
  return s;
}

TEST(Rasterizer, ProjectsWorldPointsWherePinholeCameraSaysAndStoresDepth) {
  TextureBank bank;
  const int tex = bank.add(DotTexture(64, 3));
  const geometry::PinholeCamera camera = KittiDefaultCamera().scaled(0.5);
  Rasterizer r(camera, NoHaze());
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    // A random camera pose and a target in front of it, seen at an angle.
    const Eigen::Vector3d axis =
        Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    const geometry::SE3 T_wc(
        Eigen::Quaterniond(Eigen::AngleAxisd(rng.uniform(0, 0.5), axis)),
        Eigen::Vector3d(rng.uniform(-5, 5), rng.uniform(-1, 1), rng.uniform(-5, 5)));
    const Eigen::Vector3d p_c(rng.uniform(-3, 3), rng.uniform(-1, 1), rng.uniform(6, 15));
    const Eigen::Vector3d centre = T_wc * p_c;
    const Eigen::Vector3d toward = T_wc.translation() - centre;
    Eigen::Vector3d normal(toward.x() + rng.uniform(-2, 2), 0, toward.z());
    std::vector<Triangle> tris;
    AddTarget(centre, normal, 2.0, tex, &tris);
    const cv::Mat& img = r.renderTriangles(bank, tris, T_wc);
    Eigen::Vector2d expected, found;
    ASSERT_TRUE(camera.project(T_wc.inverse() * centre, &expected));
    ASSERT_TRUE(BrightCentroid(img, 12.f, &found)) << "trial " << trial;
    EXPECT_LT((found - expected).norm(), 0.25)
        << "trial " << trial << " expected " << expected.transpose() << " found "
        << found.transpose();
    const int u = static_cast<int>(std::lround(expected.x()));
    const int v = static_cast<int>(std::lround(expected.y()));
    const double z = (T_wc.inverse() * centre).z();
    EXPECT_NEAR(1.0 / r.depth().at<float>(v, u), z, 0.05 * z);
  }
}

TEST(Rasterizer, NearerSurfaceWinsAndBackFacesAreCulled) {
  TextureBank bank;
  const int bright = bank.add(cv::Mat(4, 4, CV_8UC1, cv::Scalar(200)));
  const int dark = bank.add(cv::Mat(4, 4, CV_8UC1, cv::Scalar(50)));
  const geometry::PinholeCamera camera = KittiDefaultCamera().scaled(0.25);
  Rasterizer r(camera, NoHaze());
  const Lighting flat{Eigen::Vector3d::UnitX(), 1.0, 0.0};
  std::vector<Triangle> tris;
  const Eigen::Vector3d toward(0, 0, -1);  // facing the camera at the origin
  AddWall({-20, 0, 20}, {20, 0, 20}, 10, -10, toward, UvRect{}, dark, flat, &tris);
  AddWall({-1, 0, 10}, {1, 0, 10}, 1, -1, toward, UvRect{}, bright, flat, &tris);
  const geometry::SE3 identity;
  const cv::Mat& img = r.renderTriangles(bank, tris, identity);
  const int cx = static_cast<int>(camera.cx), cy = static_cast<int>(camera.cy);
  EXPECT_NEAR(img.at<float>(cy, cx), 200, 1);
  EXPECT_NEAR(img.at<float>(cy, 5), 50, 1);
  // Seen from behind the walls, both are back faces: nothing is drawn.
  const geometry::SE3 behind(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY())),
                             Eigen::Vector3d(0, 0, 40));
  r.renderTriangles(bank, tris, behind);
  EXPECT_EQ(cv::countNonZero(r.depth()), 0);
}

TEST(Rasterizer, ClipsTrianglesCrossingTheNearPlane) {
  TextureBank bank;
  const int gray = bank.add(cv::Mat(4, 4, CV_8UC1, cv::Scalar(120)));
  const geometry::PinholeCamera camera = KittiDefaultCamera().scaled(0.25);
  Rasterizer r(camera, NoHaze());
  // A ground plane under the camera reaching from behind it to far ahead.
  std::vector<Triangle> tris;
  const float y = 1.65f;
  Triangle a{
      {Eigen::Vector3f(-50, y, -50), Eigen::Vector3f(50, y, -50), Eigen::Vector3f(50, y, 150)},
      {Eigen::Vector2f(0, 0), Eigen::Vector2f(1, 0), Eigen::Vector2f(1, 1)},
      gray,
      1.f,
      0,
      true};
  tris.push_back(a);
  const cv::Mat& img = r.renderTriangles(bank, tris, geometry::SE3());
  // Every pixel of the bottom row sees the ground, nothing above the horizon does.
  const int bottom = camera.height - 1;
  int drawn = 0;
  for (int x = camera.width / 2; x < camera.width; ++x) drawn += r.depth().at<float>(bottom, x) > 0;
  EXPECT_EQ(drawn, camera.width - camera.width / 2);
  EXPECT_EQ(r.depth().at<float>(0, camera.width - 1), 0.f);
  EXPECT_NEAR(img.at<float>(bottom, camera.width - 1), 120, 1);
}

}  // namespace
}  // namespace hgi::sim
