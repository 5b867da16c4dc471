#include "hgi/sim/world.h"

#include <gtest/gtest.h>

#include "hgi/sim/shapes.h"

namespace hgi::sim {
namespace {

std::vector<Eigen::Vector3d> LoopPath(int laps, Shape shape = Shape::kLoop) {
  ShapeSettings s;
  s.shape = shape;
  s.laps = laps;
  s.block_length = 90;
  s.block_width = 60;
  return MakeShapeTrajectory(s).positions();
}

World MakeWorld(const std::vector<Eigen::Vector3d>& path, std::uint64_t seed = 7) {
  TextureSettings ts;
  ts.facade_max_size = 256;  // small textures keep the test fast
  return World::Build(path, {path}, WorldSettings{}, ts, seed, 2);
}

TEST(World, NothingStandsOnThePath) {
  for (Shape shape : {Shape::kLoop, Shape::kEight, Shape::kReverse}) {
    const auto path = LoopPath(1, shape);
    const World world = MakeWorld(path);
    const WorldSettings& s = world.settings();
    ASSERT_GT(world.buildings().size(), 10u) << ToString(shape);
    for (const auto& b : world.buildings())
      for (const auto& p : path)
        ASSERT_GE(b.footprint.distance(p + kDown * s.camera_height), s.clearance - 1e-6)
            << ToString(shape);
    for (const auto& slot : world.parkingSlots())
      for (const auto& p : path)
        ASSERT_GE(GroundDistance(slot.position, p), s.object_clearance - 1e-6) << ToString(shape);
    for (std::size_t i = 0; i < world.buildings().size(); ++i)
      for (std::size_t j = i + 1; j < world.buildings().size(); ++j)
        ASSERT_FALSE(world.buildings()[i].footprint.overlaps(world.buildings()[j].footprint, 0))
            << ToString(shape);
  }
}

TEST(World, ARevisitedStreetIsTheSameStreet) {
  // A start straight longer than the 80 m the road is extended beyond the path's end, so the
  // extension runs on the loop's own road, whatever the lap count.
  ShapeSettings s;
  s.block_length = 200;
  s.block_width = 60;
  s.laps = 1;
  const World once = MakeWorld(MakeShapeTrajectory(s).positions());
  s.laps = 3;
  const World twice = MakeWorld(MakeShapeTrajectory(s).positions());
  // Driving the loop again adds no road and no building: the same city is seen again.
  ASSERT_EQ(once.buildings().size(), twice.buildings().size());
  for (std::size_t i = 0; i < once.buildings().size(); ++i) {
    EXPECT_LT((once.buildings()[i].footprint.a - twice.buildings()[i].footprint.a).norm(), 1e-9);
    EXPECT_DOUBLE_EQ(once.buildings()[i].height, twice.buildings()[i].height);
  }
  EXPECT_NEAR(once.roadLength(), twice.roadLength(), 1e-9);
  EXPECT_LT(twice.roadLength(), 1.5 * ShapeLapLength(s));
}

TEST(World, SeedChangesTheCityButNotItsDeterminism) {
  const auto path = LoopPath(1);
  const World a = MakeWorld(path, 3), b = MakeWorld(path, 3), c = MakeWorld(path, 4);
  ASSERT_EQ(a.triangles().size(), b.triangles().size());
  for (std::size_t i = 0; i < a.triangles().size(); ++i)
    ASSERT_EQ(a.triangles()[i].p[0], b.triangles()[i].p[0]);
  for (int t = 0; t < a.textures().size(); ++t)
    ASSERT_EQ(cv::norm(a.textures()[t].level(0), b.textures()[t].level(0), cv::NORM_L1), 0);
  bool differs = a.buildings().size() != c.buildings().size();
  for (std::size_t i = 0; !differs && i < a.buildings().size(); ++i)
    differs = a.buildings()[i].height != c.buildings()[i].height;
  EXPECT_TRUE(differs);
}

TEST(World, FootprintGeometry) {
  Footprint f;
  f.a = Eigen::Vector3d(0, 0, 0);
  f.b = Eigen::Vector3d(10, 0, 0);
  f.outward = Eigen::Vector3d(0, 0, 1);
  f.depth = 5;
  EXPECT_DOUBLE_EQ(f.distance(Eigen::Vector3d(5, 3, 2)), 0);
  EXPECT_DOUBLE_EQ(f.distance(Eigen::Vector3d(5, 0, -3)), 3);
  EXPECT_DOUBLE_EQ(f.distance(Eigen::Vector3d(13, 0, 9)), 5);
  Footprint g = f;
  g.a.x() += 9;
  g.b.x() += 9;
  EXPECT_TRUE(f.overlaps(g, 0));
  g.a.x() += 2;
  g.b.x() += 2;
  EXPECT_FALSE(f.overlaps(g, 0));
  EXPECT_TRUE(f.overlaps(g, 1.5));
}

}  // namespace
}  // namespace hgi::sim
