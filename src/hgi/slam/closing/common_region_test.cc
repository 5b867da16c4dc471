#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>

#include "hgi/slam/closing/common_region.h"
#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/place/descriptor_place_recognizer.h"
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

std::vector<Eigen::Vector3d> Slice(const std::vector<Eigen::Vector3d>& v, std::size_t from,
                                   std::size_t to) {
  return {v.begin() + static_cast<std::ptrdiff_t>(from),
          v.begin() + static_cast<std::ptrdiff_t>(to)};
}
Descriptors Slice(const Descriptors& v, std::size_t from, std::size_t to) {
  return {v.begin() + static_cast<std::ptrdiff_t>(from),
          v.begin() + static_cast<std::ptrdiff_t>(to)};
}

// A first pass of three keyframes A, B, C along a street of 90 points: A sees points 0-39, B
// 25-64, C 50-89 (A-B and B-C covisible through 15 points each). The revisiting query sees
// points 30-69, with the same texture a few bits off, through map points of its own (made
// with a second keyframe of its pass): the place the query sees is spread over the first pass.
struct SpreadRevisit {
  Map map;
  std::shared_ptr<KeyFrame> a, b, c, query, query_neighbour;
};

void MakeSpreadRevisit(SpreadRevisit& r) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(-3, 3), y(-1.5, 1.5), z(8, 16);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 90; ++i) points.emplace_back(x(rng), y(rng), z(rng));
  const Descriptors texture = RandomDescriptors(points.size(), rng);
  const geometry::SE3 pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  const auto keyframe_of = [&](std::size_t from, std::size_t to) {
    auto kf = Observe(r.map, Slice(points, from, to), Slice(texture, from, to), pose);
    return kf;
  };
  r.a = keyframe_of(0, 40);
  r.b = keyframe_of(25, 65);
  r.c = keyframe_of(50, 90);
  // One map point per scene point, observed by each keyframe that sees it.
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto p = std::make_shared<MapPoint>(r.map.newMapPointId(), points[i], i < 40 ? r.a : r.b);
    for (const auto& [kf, from, to] :
         {std::tuple{r.a, 0u, 40u}, std::tuple{r.b, 25u, 65u}, std::tuple{r.c, 50u, 90u}}) {
      if (i < from || i >= to) continue;
      kf->addMapPoint(p, i - from);
      p->addObservation(kf, i - from);
    }
    p->computeDistinctiveDescriptor();
    p->updateNormalAndDepth();
    r.map.addMapPoint(p);
  }
  for (const auto& kf : {r.a, r.b, r.c}) kf->updateConnections();
  const auto seen = Slice(points, 30, 70);
  r.query = Observe(r.map, seen, Flipped(Slice(texture, 30, 70), 8, rng), pose);
  r.query_neighbour = Observe(r.map, seen, Flipped(Slice(texture, 30, 70), 8, rng), pose);
  Triangulated(r.map, seen, {r.query, r.query_neighbour});
}

TEST(CommonRegion, MatchesTheCandidatesCovisibleKeyFramesEachPointOnce) {
  SpreadRevisit r;
  MakeSpreadRevisit(r);
  const DescriptorPlaceRecognizer place;
  const MatcherSettings matcher;
  PointMatches alone = SearchKeyFrames(*r.query, *r.a, {}, 0.75f, true, matcher);
  // A alone shares points 30-39: under ORB-SLAM2's 20 BoW matches.
  EXPECT_EQ(CountMatches(alone), 10);
  const CommonRegion region = SearchCommonRegion(*r.query, r.a, alone, 10, 0.75f, place, matcher);
  // A and its covisible B (C is B's neighbour, not A's): points 30-64 once each.
  EXPECT_EQ(region.count, 35);
  EXPECT_EQ(region.reference, r.b);  // B has the most matches of its own (35)
  EXPECT_FALSE(region.near_query);
  std::set<const MapPoint*> distinct;
  for (const auto& p : region.matches)
    if (p) distinct.insert(p.get());
  EXPECT_EQ(distinct.size(), 35u);
  // With no covisible keyframe searched the region is the candidate alone.
  const CommonRegion none = SearchCommonRegion(*r.query, r.a, alone, 0, 0.75f, place, matcher);
  EXPECT_EQ(none.count, 10);
  EXPECT_EQ(none.reference, r.a);
}

TEST(CommonRegion, ARegionHoldingANeighbourOfTheQueryIsFlagged) {
  SpreadRevisit r;
  MakeSpreadRevisit(r);
  // The query's pass now also observes points of B: B becomes covisible with the query.
  const auto points_b = r.b->mapPoints();
  for (std::size_t i = 0; i < 20; ++i) {
    r.query_neighbour->addMapPoint(points_b[i], i);
    points_b[i]->addObservation(r.query_neighbour, i);
  }
  for (const auto& kf : {r.b, r.query_neighbour, r.query}) kf->updateConnections();
  const DescriptorPlaceRecognizer place;
  const MatcherSettings matcher;
  // The query itself is not covisible with B; its neighbour is, and B is in A's region.
  const CommonRegion region = SearchCommonRegion(
      *r.query_neighbour, r.a, SearchKeyFrames(*r.query_neighbour, *r.a, {}, 0.75f, true, matcher),
      10, 0.75f, place, matcher);
  EXPECT_TRUE(region.near_query);
}

}  // namespace
}  // namespace hgi::slam
