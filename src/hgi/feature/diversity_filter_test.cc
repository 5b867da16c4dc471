#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hgi/feature/diversity_filter.h"

namespace hgi::feature {
namespace {

constexpr int kDims = 8;

cv::Mat Direction(int axis) {
  cv::Mat d = cv::Mat::zeros(1, kDims, CV_32F);
  d.at<float>(axis % kDims) = 1;
  return d;
}

void Add(GeometricFeatures& f, cv::Point2f p, const cv::Mat& descriptor) {
  f.keypoints.emplace_back(p, 8.f);
  f.descriptors.push_back(descriptor);
}

// `count` keypoints on a circle of radius `r` around `centre`, all with `descriptor`.
void Ring(GeometricFeatures& f, cv::Point2f centre, float r, int count, const cv::Mat& descriptor) {
  for (int i = 0; i < count; ++i) {
    const double a = 2 * CV_PI * i / count;
    Add(f, centre + cv::Point2f(r * float(std::cos(a)), r * float(std::sin(a))), descriptor);
  }
}

TEST(DiversityFilter, KeypointWithManySimilarNeighboursIsDiscarded) {
  GeometricFeatures f;
  Add(f, {100, 100}, Direction(0));
  Ring(f, {100, 100}, 5, 11, Direction(0));  // 11 > N = 10 neighbours, identical descriptors
  DiversitySettings s;
  s.distance = DiversityDistance::kSquared;  // radius sqrt(50) = 7.07 px
  const auto kept = DiversityFilterIndices(f, s);
  // The centre sees 11 identical neighbours: similarity 1 > 0.6, discarded. Each ring point
  // sees the centre and its ring neighbours within 7.07 px: fewer than 11, kept.
  ASSERT_EQ(kept.size(), 11u);
  EXPECT_EQ(kept.front(), 1);
}

TEST(DiversityFilter, DistinctiveOrSparseKeypointsAreKept) {
  GeometricFeatures distinct;
  Add(distinct, {100, 100}, Direction(0));
  for (int i = 0; i < 11; ++i)
    Add(distinct, {100 + 5 * float(std::cos(i)), 100 + 5 * float(std::sin(i))},
        Direction(1 + i % 7));
  DiversitySettings s;
  s.distance = DiversityDistance::kSquared;
  EXPECT_EQ(DiversityFilterIndices(distinct, s).size(), 12u);  // orthogonal descriptors

  GeometricFeatures sparse;  // exactly N = 10 identical neighbours: |M_i| <= N keeps it
  Add(sparse, {100, 100}, Direction(0));
  Ring(sparse, {100, 100}, 5, 10, Direction(0));
  EXPECT_EQ(DiversityFilterIndices(sparse, s).size(), 11u);
}

TEST(DiversityFilter, MeanSimilarityIsComparedWithSMin) {
  // 11 neighbours: 7 identical (cos 1) and 4 orthogonal (cos 0): mean 7/11 = 0.636.
  GeometricFeatures f;
  Add(f, {50, 50}, Direction(0));
  for (int i = 0; i < 11; ++i)
    Add(f, {50 + 6 * float(std::cos(i * 0.57)), 50 + 6 * float(std::sin(i * 0.57))},
        Direction(i < 7 ? 0 : 1));
  DiversitySettings s;
  s.distance = DiversityDistance::kSquared;
  s.s_min = 0.6;
  auto kept = DiversityFilterIndices(f, s);
  EXPECT_EQ(std::count(kept.begin(), kept.end(), 0), 0) << "0.636 > 0.6: discarded";
  s.s_min = 0.65;
  kept = DiversityFilterIndices(f, s);
  EXPECT_EQ(std::count(kept.begin(), kept.end(), 0), 1) << "0.636 <= 0.65: kept";
}

TEST(DiversityFilter, SquaredAndPlainReadingsOfT) {
  // 11 identical neighbours at 20 px: outside sqrt(50) = 7.07 px, inside 50 px.
  GeometricFeatures f;
  Add(f, {200, 200}, Direction(3));
  Ring(f, {200, 200}, 20, 11, Direction(3));
  DiversitySettings s;
  s.distance = DiversityDistance::kSquared;
  EXPECT_EQ(DiversityFilterIndices(f, s).size(), 12u);
  s.distance = DiversityDistance::kPlain;
  // Plain: the centre has 11 neighbours and goes; each ring point has the centre and the
  // other 10 ring points (chord at most 40 px < 50) within 50 px: 11 > N, all go.
  EXPECT_TRUE(DiversityFilterIndices(f, s).empty());
  EXPECT_EQ(ParseDiversityDistance("plain"), DiversityDistance::kPlain);
  EXPECT_EQ(ParseDiversityDistance(ToString(DiversityDistance::kSquared)),
            DiversityDistance::kSquared);
  EXPECT_THROW(ParseDiversityDistance("cubed"), std::exception);
}

TEST(DiversityFilter, DecisionsDoNotDependOnOrder) {
  GeometricFeatures f;
  cv::RNG rng(7);
  for (int i = 0; i < 300; ++i)
    Add(f, {rng.uniform(0.f, 100.f), rng.uniform(0.f, 100.f)}, Direction(rng.uniform(0, 2)));
  DiversitySettings s;
  s.distance = DiversityDistance::kPlain;
  s.T = 12;
  const auto kept = DiversityFilterIndices(f, s);
  EXPECT_GT(kept.size(), 0u);
  EXPECT_LT(kept.size(), f.size());
  std::vector<int> reversed_order(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) reversed_order[i] = static_cast<int>(f.size() - 1 - i);
  const GeometricFeatures r = f.select(reversed_order);
  auto kept_r = DiversityFilterIndices(r, s);
  for (int& i : kept_r) i = static_cast<int>(f.size()) - 1 - i;
  std::sort(kept_r.begin(), kept_r.end());
  EXPECT_EQ(kept, kept_r);
  EXPECT_TRUE(DiversityFilterIndices(GeometricFeatures{}, s).empty());
}

}  // namespace
}  // namespace hgi::feature
