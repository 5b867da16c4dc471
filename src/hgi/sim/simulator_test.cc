#include "hgi/sim/simulator.h"

#include <gtest/gtest.h>

#include "hgi/sim/shapes.h"
#include "hgi/sim/source.h"

namespace hgi::sim {
namespace {

io::Trajectory SmallLoop(int laps) {
  ShapeSettings s;
  s.laps = laps;
  s.block_length = 90;
  s.block_width = 60;
  return MakeShapeTrajectory(s);
}

SimSettings FastSettings() {
  SimSettings s;
  s.textures.facade_max_size = 256;
  return s;
}

/// Back-projects textured pixels of frame a with their rendered depth and the written pose,
/// projects them into frame b with its written pose, and returns the share whose depth
/// rendered in b agrees: the ground truth is the geometry that was rendered.
double DepthAgreement(const Simulator& sim, std::size_t a, std::size_t b) {
  const auto& cam = sim.camera();
  auto ctx_a = sim.makeContext();
  auto ctx_b = sim.makeContext();
  sim.render(a, ctx_a.get());
  sim.render(b, ctx_b.get());
  const cv::Mat depth_a = ctx_a->rasterizer.depth().clone();
  const cv::Mat& depth_b = ctx_b->rasterizer.depth();
  const geometry::SE3 T_ba =
      sim.groundTruth().poses[b].pose.inverse() * sim.groundTruth().poses[a].pose;
  int tested = 0, agreed = 0;
  for (int v = 4; v < cam.height - 4; v += 6)
    for (int u = 4; u < cam.width - 4; u += 6) {
      const float q = depth_a.at<float>(v, u);
      if (q <= 0) continue;
      const double z = 1.0 / q;
      const Eigen::Vector3d p_a(z * (u - cam.cx) / cam.fx, z * (v - cam.cy) / cam.fy, z);
      Eigen::Vector2d px;
      const Eigen::Vector3d p_b = T_ba * p_a;
      if (!cam.project(p_b, &px)) continue;
      const int ub = static_cast<int>(std::lround(px.x())),
                vb = static_cast<int>(std::lround(px.y()));
      if (ub < 0 || vb < 0 || ub >= cam.width || vb >= cam.height) continue;
      ++tested;
      const float qb = depth_b.at<float>(vb, ub);
      if (qb > 0 && std::abs(1.0 / qb - p_b.z()) < 0.03 * p_b.z()) ++agreed;
    }
  EXPECT_GT(tested, 200);
  return tested > 0 ? static_cast<double>(agreed) / tested : 0;
}

TEST(Simulator, GroundTruthPosesReproduceTheRenderedGeometry) {
  SimSettings s = FastSettings();
  s.vehicles.enabled = false;  // oncoming cars move between frames
  const Simulator sim(SmallLoop(1), KittiDefaultCamera().scaled(0.5), s);
  EXPECT_GT(DepthAgreement(sim, 10, 11), 0.9);
  EXPECT_GT(DepthAgreement(sim, 30, 36), 0.85);
}

TEST(Simulator, LateralOffsetOnRevisitsIsInTheWrittenPoses) {
  SimSettings s = FastSettings();
  s.vehicles.enabled = false;
  s.lateral_offset = 1.5;
  const io::Trajectory path = SmallLoop(2);
  const Simulator sim(path, KittiDefaultCamera().scaled(0.5), s);
  const auto& offsets = sim.lateralOffsets();
  const std::size_t lap = path.size() / 2;
  EXPECT_DOUBLE_EQ(offsets[10], 0.0);
  EXPECT_DOUBLE_EQ(offsets[lap + lap / 2], 1.5);
  const std::size_t i = lap + lap / 2;
  const Eigen::Vector3d moved =
      path.poses[i].pose.inverse() * sim.groundTruth().poses[i].pose.translation();
  EXPECT_NEAR(moved.x(), 1.5, 1e-9);  // to the camera's right
  EXPECT_NEAR(moved.norm(), 1.5, 1e-9);
  EXPECT_GT(DepthAgreement(sim, i, i + 1), 0.9);
}

TEST(Simulator, FramesRenderTheSameInAnyOrderAndContext) {
  const Simulator sim(SmallLoop(1), KittiDefaultCamera().scaled(0.25), FastSettings());
  auto c1 = sim.makeContext();
  auto c2 = sim.makeContext();
  const cv::Mat a = sim.render(20, c1.get());
  sim.render(3, c2.get());
  const cv::Mat b = sim.render(20, c2.get());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_L1), 0);
  EXPECT_GT(cv::norm(a, sim.render(21, c1.get()), cv::NORM_L1), 0);
}

TEST(Simulator, RadialDistortionRendersTheDistortedCamera) {
  geometry::PinholeCamera cam = KittiDefaultCamera().scaled(0.25);
  cam.distortion = geometry::DistortionModel::kRadialTangential;
  cam.coeffs = {-0.2, 0.05, 0, 0, 0};
  SimSettings s = FastSettings();
  s.appearance.noise_sigma = 0;
  const Simulator sim(SmallLoop(1), cam, s);
  auto ctx = sim.makeContext();
  const cv::Mat img = sim.render(5, ctx.get());
  EXPECT_EQ(img.cols, cam.width);
  EXPECT_EQ(img.rows, cam.height);
  // Barrel distortion shows more than the ideal camera: the canvas is larger.
  EXPECT_GT(ctx->rasterizer.camera().width, cam.width);
}

TEST(Simulator, RevisitsFollowTheLoopGroundTruthRule) {
  const io::Trajectory path = SmallLoop(2);
  const auto revisit = FindRevisits(path.positions(), 6.0, 50, 30.0);
  const std::size_t lap = path.size() / 2;
  EXPECT_FALSE(revisit[lap / 2]);
  EXPECT_TRUE(revisit[lap + lap / 2]);
}

}  // namespace
}  // namespace hgi::sim
