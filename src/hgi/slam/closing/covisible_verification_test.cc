#include <gtest/gtest.h>

#include <random>

#include "hgi/slam/closing/covisible_verification.h"
#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/testing/box_world.h"
#include "hgi/slam/testing/synthetic_keyframes.h"

namespace hgi::slam {
namespace {

using testing::Camera;
using testing::Descriptors;
using testing::Flipped;
using testing::Observe;
using testing::RandomDescriptors;
using testing::Triangulated;

// A street of facade points 8-16 m ahead, all in view of every camera; camera c of a pass at
// x = 0.4 c (sideways motion, with parallax), looking along +z.
std::vector<Eigen::Vector3d> Street(std::mt19937& rng) {
  std::uniform_real_distribution<double> x(-2.5, 2.5), y(-1.5, 1.5), z(8, 16);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 300; ++i) points.emplace_back(x(rng), y(rng), z(rng));
  return points;
}

geometry::SE3 PassPose(int c) {
  return geometry::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.4 * c, 0, 0));
}

struct Revisit {
  Map map;
  std::shared_ptr<KeyFrame> query;
  std::vector<std::shared_ptr<MapPoint>> loop_points;
};

// First pass: two keyframes make the loop's map points. Second pass: the query (at the first
// pass's first pose) and four covisible keyframes further on; the query sees the loop's
// texture; the neighbours see it too (`neighbours_see_it`), or another texture at the same
// image positions (a look-alike: the query's view alone repeats the old place).
void MakeRevisit(bool neighbours_see_it, Revisit& r) {
  std::mt19937 rng(7);
  const auto points = Street(rng);
  const Descriptors texture = RandomDescriptors(points.size(), rng);
  const auto old0 = Observe(r.map, points, texture, PassPose(0));
  const auto old1 = Observe(r.map, points, Flipped(texture, 6, rng), PassPose(1));
  r.loop_points = Triangulated(r.map, points, {old0, old1});
  const Descriptors other = RandomDescriptors(points.size(), rng);
  std::vector<std::shared_ptr<KeyFrame>> pass{
      Observe(r.map, points, Flipped(texture, 10, rng), PassPose(0))};
  for (int c = 1; c <= 4; ++c)
    pass.push_back(Observe(r.map, points,
                           neighbours_see_it ? Flipped(texture, 10, rng) : Flipped(other, 10, rng),
                           PassPose(c)));
  Triangulated(r.map, points, pass);  // the second pass's own points make it covisible
  r.query = pass.front();
}

TEST(CovisibleVerification, ATrueRevisitIsSeenFromTheCovisibleKeyFrames) {
  Revisit r;
  MakeRevisit(true, r);
  const CovisibleVerificationSettings settings;
  // The correction of a true loop: the query's pose in the old pass's frame (here the same).
  const auto v = VerifyInCovisibles(*r.query, geometry::Sim3(r.query->pose()), r.loop_points,
                                    settings, MatcherSettings{});
  ASSERT_EQ(v.matches.size(), 4u);
  for (const int n : v.matches) EXPECT_GE(n, 250);  // of 300 points in view
  EXPECT_EQ(v.verified, 4);
  EXPECT_TRUE(v.passed);
}

TEST(CovisibleVerification, ALookAlikeSeenOnlyByTheQueryIsRejected) {
  Revisit r;
  MakeRevisit(false, r);
  const CovisibleVerificationSettings settings;
  const auto v = VerifyInCovisibles(*r.query, geometry::Sim3(r.query->pose()), r.loop_points,
                                    settings, MatcherSettings{});
  ASSERT_EQ(v.matches.size(), 4u);
  for (const int n : v.matches) EXPECT_LT(n, settings.min_matches);
  EXPECT_EQ(v.verified, 0);
  EXPECT_FALSE(v.passed);
  // Switched off, the check lets it through.
  CovisibleVerificationSettings off = settings;
  off.min_keyframes = 0;
  EXPECT_TRUE(VerifyInCovisibles(*r.query, geometry::Sim3(r.query->pose()), r.loop_points, off,
                                 MatcherSettings{})
                  .passed);
}

TEST(CovisibleVerification, AWrongCorrectionFindsNothingInTheCovisibleKeyFrames) {
  // The right place but a correction 1.5 m off sideways: the projections miss the keypoints.
  Revisit r;
  MakeRevisit(true, r);
  const geometry::SE3 off(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.5, 0, 0));
  const auto v = VerifyInCovisibles(*r.query, geometry::Sim3(off * r.query->pose()), r.loop_points,
                                    CovisibleVerificationSettings{}, MatcherSettings{});
  EXPECT_FALSE(v.passed);
}

}  // namespace
}  // namespace hgi::slam
