#include "hgi/sim/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "hgi/sim/clearance_check.h"
#include "hgi/sim/rasterizer.h"
#include "hgi/sim/shapes.h"
#include "hgi/sim/source.h"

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

/// A block driven twice, the second lap climbing `rise` metres (descending if negative) on a
/// 60 m ramp after its first corner and staying there: two passes over the same streets at
/// different heights. (Not on the start straight: the road extended 80 m beyond the path's
/// end runs there, at the final height, and would be a third level over the ramp.)
struct TwoLevels {
  std::vector<geometry::SE3> poses;
  std::vector<bool> lower_flat;  ///< frames on the lower level, off the ramp
  std::vector<bool> upper_over;  ///< frames on the upper level with the whole drop below
};
TwoLevels TwoLevelPath(double rise, double ramp = 60.0) {
  constexpr double kRampStart = 120.0;  // metres into the second lap
  const double kRamp = ramp;
  ShapeSettings s;
  s.laps = 2;
  const io::Trajectory t = MakeShapeTrajectory(s);
  const double lap = ShapeLapLength(s);
  TwoLevels out;
  double arc = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0) arc += (t.poses[i].pose.translation() - t.poses[i - 1].pose.translation()).norm();
    Eigen::Vector3d c = t.poses[i].pose.translation();
    c -= kDown * (rise * std::clamp((arc - lap - kRampStart) / kRamp, 0.0, 1.0));
    out.poses.emplace_back(t.poses[i].pose.rotationMatrix(), c);
    const double ramp_end = kRampStart + kRamp;
    const bool first = arc<lap, second_off_ramp = arc> lap + ramp_end;
    out.lower_flat.push_back(rise > 0 ? first : second_off_ramp);
    out.upper_over.push_back(rise > 0 ? second_off_ramp : first && arc > ramp_end);
  }
  return out;
}

/// Height of the ground surface of triangle t under c (y, down), if c is over it.
bool SurfaceUnder(const Triangle& t, const Eigen::Vector3d& c, double* y) {
  const Eigen::Vector2d a(t.p[0].x(), t.p[0].z()), b(t.p[1].x(), t.p[1].z()),
      d(t.p[2].x(), t.p[2].z()), q(c.x(), c.z());
  const double area = (b - a).x() * (d - a).y() - (b - a).y() * (d - a).x();
  if (std::abs(area) < 1e-9) return false;
  const double l1 = ((q - a).x() * (d - a).y() - (q - a).y() * (d - a).x()) / area;
  const double l2 = ((b - a).x() * (q - a).y() - (b - a).y() * (q - a).x()) / area;
  constexpr double kOnEdge = 1e-6;  // a point on a shared edge belongs to both triangles
  if (l1 < -kOnEdge || l2 < -kOnEdge || l1 + l2 > 1 + kOnEdge) return false;
  *y = (1 - l1 - l2) * t.p[0].y() + l1 * t.p[1].y() + l2 * t.p[2].y();
  return true;
}

/// What a camera has around it: the nearest ground surface under it (metres below, inf if
/// none) and whether ground lies in the metre above it within its view (45 degrees either
/// side, KITTI's is 41, to 50 m), the old mean-height road did at KITTI 02's 4.4 m passes.
struct View {
  double below = std::numeric_limits<double>::infinity();
  bool band_clear = true;
};
View Look(const World& world, const geometry::SE3& pose) {
  constexpr double kHalfFov = 0.785, kViewRange = 50.0, kBandAbove = 1.0;
  const Eigen::Vector3d c = pose.translation();
  const Eigen::Vector3d forward = pose.rotationMatrix().col(2);
  View view;
  world.forEachTriangleNear(c, kViewRange, [&](int id) {
    const Triangle& t = world.triangles()[static_cast<std::size_t>(id)];
    if (t.ground_layer < 0) return;
    double y = 0;
    if (SurfaceUnder(t, c, &y) && y > c.y()) view.below = std::min(view.below, y - c.y());
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    bool seen = false;
    for (const auto& p : t.p) {
      const Eigen::Vector3d v = p.cast<double>() - c;
      const double ahead = v.dot(forward);
      const double across = (v - forward * ahead - kDown * v.y()).norm();
      seen |= ahead > 0 && ahead < kViewRange && std::atan2(across, ahead) < kHalfFov;
      lo = std::min(lo, -v.y());  // height above the camera
      hi = std::max(hi, -v.y());
    }
    if (seen && hi > 0 && lo < kBandAbove) view.band_clear = false;
  });
  return view;
}

TEST(World, EachLevelDrivesOnItsOwnRoad) {
  for (double rise : {0.0, 4.4, 6.0, -6.0}) {
    const TwoLevels path = TwoLevelPath(rise);
    std::vector<Eigen::Vector3d> centres;
    for (const auto& T : path.poses) centres.push_back(T.translation());
    const World world = MakeWorld(centres);
    const WorldSettings& s = world.settings();
    // 4.4 m is one street whose GPS heights differ (a shared road), 6 m an overpass.
    EXPECT_EQ(world.separatedSamples() > 0, std::abs(rise) > s.overpass_clearance) << rise;
    // The road is extended 20 m before the start; the second lap, arriving at its tip from
    // behind, leaves a gap of about 5 m there, on any trajectory (not a level's doing).
    const Eigen::Vector3d tip =
        path.poses[0].translation() - path.poses[0].rotationMatrix().col(2) * 20.0;
    for (std::size_t i = 0; i < path.poses.size(); ++i) {
      if (GroundDistance(path.poses[i].translation(), tip) < s.cover_radius + s.sample_spacing)
        continue;
      // Known limit: where a descending lap enters its own road, the shared road lowered for
      // it reaches ahead over its ramp (LevelsDoNotAlternate... counts those frames).
      const bool on_ramp = !path.lower_flat[i] && !path.upper_over[i] && i > path.poses.size() / 2;
      if (rise < 0 && on_ramp) continue;
      const View view = Look(world, path.poses[i]);
      // The camera is above its road, never under or in it.
      ASSERT_GE(view.below, s.min_camera_height - 1e-3) << "rise " << rise << " frame " << i;
      // ... and no road lies below the lower level's.
      ASSERT_LE(view.below, s.camera_height + std::abs(rise) + 1e-3) << "rise " << rise << " " << i;
      // Where the levels are apart, the lower one sees no road surface just above it (on the
      // ramp the road itself climbs in front of the camera, so only level ground is checked).
      // Passes 4.4 m apart share a road: there, 50 m ahead of the lower lap's frames 29-76, the
      // probe meets a street that ramps to the shared road (docs/SIMULATOR.md, "Known limits").
      if (path.lower_flat[i] && std::abs(rise) > s.overpass_clearance) {
        EXPECT_TRUE(view.band_clear) << "rise " << rise << " frame " << i;
      }
    }
  }
}

std::vector<Eigen::Vector3d> Centres(const TwoLevels& path) {
  std::vector<Eigen::Vector3d> centres;
  for (const auto& T : path.poses) centres.push_back(T.translation());
  return centres;
}

/// The clearance check over every frame of a two-lap world but those next to the tip of the
/// road's start extension (see EachLevelDrivesOnItsOwnRoad).
std::size_t BadFrames(const World& world, const TwoLevels& path, std::string* where) {
  const ClearanceCheckSettings check;
  const auto frames = MeasureClearance(world, path.poses, KittiDefaultCamera(), check);
  const WorldSettings& s = world.settings();
  const Eigen::Vector3d tip =
      path.poses[0].translation() - path.poses[0].rotationMatrix().col(2) * 20.0;
  std::vector<FrameClearance> kept;
  for (std::size_t i = 0; i < frames.size(); ++i)
    kept.push_back(GroundDistance(path.poses[i].translation(), tip) <
                           s.cover_radius + s.sample_spacing
                       ? FrameClearance{s.camera_height, std::numeric_limits<double>::infinity()}
                       : frames[i]);
  *where = DescribeBadFrames(kept, check);
  return CountBadFrames(kept, check);
}

/// The two-lap world with the default settings, and with the rule before this one: two
/// levels wherever the passes differ by more than 3 m, decided sample by sample.
World LevelWorld(const TwoLevels& path, bool per_sample_rule) {
  WorldSettings s;
  if (per_sample_rule) s.overpass_clearance = s.level_exit = 3.0;
  TextureSettings ts;
  ts.facade_max_size = 256;  // small textures keep the test fast
  return World::Build(Centres(path), {Centres(path)}, s, ts, 7, 2);
}

TEST(World, LevelsDoNotAlternateWhereTheHeightDifferenceRampsThroughTheBound) {
  // The second lap climbs (or descends) on a 60 or 150 m ramp: its height difference to the
  // first lap passes the bounds over tens of metres, as KITTI 08's frames 1687-1824 do.
  // Decided sample by sample, the road alternated there between the shared and the separate
  // one, and the other level's road came within a metre above the lower camera; the check
  // finds that in every case. Now a climbing second lap leaves nothing; a descending one
  // (the first lap's road above it) leaves 17 frames where the lower lap enters its own
  // road, the upper road 1.9-2.9 m above it, against 23 and 45 (docs/SIMULATOR.md).
  for (double ramp : {60.0, 150.0}) {
    for (double rise : {4.4, 6.0, -6.0}) {
      const TwoLevels path = TwoLevelPath(rise, ramp);
      const World world = LevelWorld(path, false);
      EXPECT_EQ(world.separatedSamples() > 0, std::abs(rise) > world.settings().overpass_clearance)
          << rise;
      std::string where, before;
      const std::size_t bad = BadFrames(world, path, &where);
      const std::size_t old_bad = BadFrames(LevelWorld(path, true), path, &before);
      EXPECT_GT(old_bad, 0u) << "rise " << rise << " ramp " << ramp;
      if (rise > 0) {
        EXPECT_EQ(bad, 0u) << "rise " << rise << " ramp " << ramp << "\n" << where;
      } else {
        EXPECT_LT(bad, old_bad) << "rise " << rise << " ramp " << ramp << "\n" << where;
      }
      std::printf("rise %.1f ramp %.0f: %zu bad frames, %zu with the per-sample rule\n", rise, ramp,
                  bad, old_bad);
    }
  }
}

TEST(World, ClearanceCheckFindsACameraUnderAnotherLevel) {
  // A camera put 4 m up from the lower level of a 6 m overpass is 0.35 m under the upper
  // road; one put 1 m down is 0.65 m above its road.
  const TwoLevels path = TwoLevelPath(6.0);
  const World world = MakeWorld(Centres(path));
  std::size_t i = 0;
  while (!path.lower_flat[i] || !path.upper_over[(i + path.poses.size() / 2) % path.poses.size()])
    ++i;
  const geometry::SE3& T = path.poses[i];
  const ClearanceCheckSettings check;
  const auto at = [&](double up) {
    return geometry::SE3(T.rotationMatrix(), T.translation() - kDown * up);
  };
  const auto frames = MeasureClearance(world, {T, at(4.0), at(-1.0)}, KittiDefaultCamera(), check);
  EXPECT_FALSE(IsBadClearance(frames[0], check));
  EXPECT_NEAR(frames[0].height, world.settings().camera_height, 0.05);
  EXPECT_TRUE(IsBadClearance(frames[1], check));
  EXPECT_LT(frames[1].clearance, 0.5);
  EXPECT_GT(frames[1].share, 0.2);
  EXPECT_TRUE(IsBadClearance(frames[2], check));
  EXPECT_NEAR(frames[2].height, world.settings().camera_height - 1.0, 0.05);
}

TEST(World, ASteepClimbGetsARoadNoSteeperThanTheGradeBound) {
  // KITTI 08 starts by rising 9 m over 13 m of ground. Followed, its road was a staircase
  // through the view; now it climbs at max_grade and the camera rises above it.
  std::vector<Eigen::Vector3d> path;
  for (int i = 0; i <= 200; ++i) {
    const double z = 0.5 * i;  // metres forward
    const double up = std::clamp(z - 20.0, 0.0, 10.0) * 0.7;
    path.emplace_back(0, -up, z);
  }
  const World world = MakeWorld(path);
  const WorldSettings& s = world.settings();
  std::vector<geometry::SE3> poses;
  for (const auto& c : path) poses.emplace_back(Eigen::Matrix3d::Identity(), c);
  const auto frames =
      MeasureClearance(world, poses, KittiDefaultCamera(), ClearanceCheckSettings{});
  double highest = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    // The road is never raised (the ground is probed height_probe ahead, on the ramp).
    ASSERT_GE(frames[i].height,
              s.camera_height - s.max_grade * ClearanceCheckSettings{}.height_probe - 1e-3)
        << i;
    highest = std::max(highest, frames[i].height);
  }
  // 7 m climbed over 10 m, the road 3 m of it: the camera 4 m higher than on level ground.
  EXPECT_NEAR(highest, s.camera_height + 7.0 - s.max_grade * 10.0, 0.3);
}

TEST(World, TheUpperLevelSeesItsOwnRoadNotTheStreetBelow) {
  // The upper lap is driven first, so its road has the lower triangle ids: painted in id
  // order alone, the street below would cover it.
  const TwoLevels path = TwoLevelPath(-6.0);
  std::vector<Eigen::Vector3d> centres;
  for (const auto& T : path.poses) centres.push_back(T.translation());
  const World world = MakeWorld(centres);
  const geometry::PinholeCamera camera = KittiDefaultCamera().scaled(0.25);
  Rasterizer r(camera, RasterSettings{});
  // Upper-level frames over the lower road: the image's bottom row, looking down in front,
  // meets the own road 1.65 m below, not the one 7.65 m below.
  const int rows = camera.height;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < path.poses.size(); i += 25) {
    if (!path.upper_over[i]) continue;
    r.render(world, {}, path.poses[i]);
    const double ray_y = (rows - 1 - camera.cy) / camera.fy;  // y per unit depth
    const double own_depth = world.settings().camera_height / ray_y;
    const float inv_z = r.depth().at<float>(rows - 1, camera.width / 2);
    ASSERT_GT(inv_z, 0.f) << i;
    EXPECT_NEAR(1.0 / inv_z, own_depth, 0.1 * own_depth) << "frame " << i;
    ++checked;
  }
  EXPECT_GT(checked, 5u);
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
