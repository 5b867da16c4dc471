#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "hgi/feature/triple_merge.h"

namespace hgi::feature {
namespace {

constexpr int kDims = 16;

// A unit descriptor pointing mostly along `axis`, tilted towards axis+1 by `tilt` radians, so
// that two descriptors of one axis have cosine cos(tilt_a - tilt_b).
cv::Mat Descriptor(int axis, double tilt = 0) {
  cv::Mat d = cv::Mat::zeros(1, kDims, CV_32F);
  d.at<float>(axis) = static_cast<float>(std::cos(tilt));
  d.at<float>((axis + 1) % kDims) = static_cast<float>(std::sin(tilt));
  return d;
}

GeometricFeatures Set(const std::vector<cv::Mat>& descriptors) {
  GeometricFeatures f;
  for (std::size_t i = 0; i < descriptors.size(); ++i) {
    f.keypoints.emplace_back(cv::Point2f(10.f * float(i), 0.f), 8.f);
    f.descriptors.push_back(descriptors[i]);
  }
  return f;
}

int CountFrom(const MergedFeatures& m, TripleSource s) {
  return static_cast<int>(std::count(m.source.begin(), m.source.end(), s));
}

TEST(TripleMerge, RemovesCrossFrameDuplicatesDownToTheTarget) {
  // Places 0..3 in the centre; the neighbours see 0..3 again (near-duplicates) plus one place
  // each that the centre missed (axes 8 and 9).
  const GeometricFeatures centre =
      Set({Descriptor(0), Descriptor(2), Descriptor(4), Descriptor(6)});
  const GeometricFeatures prev = Set({Descriptor(0, 0.05), Descriptor(2, 0.05), Descriptor(4, 0.05),
                                      Descriptor(6, 0.05), Descriptor(8)});
  const GeometricFeatures next = Set({Descriptor(0, -0.05), Descriptor(2, -0.05),
                                      Descriptor(4, -0.05), Descriptor(6, -0.05), Descriptor(10)});
  const MergedFeatures m = TripleMerge(prev, centre, next, 6);
  ASSERT_EQ(m.features.size(), 6u);
  ASSERT_EQ(m.source.size(), 6u);
  // Each place survives once; the two places only a neighbour saw are kept.
  std::vector<int> axes;
  for (int r = 0; r < m.features.descriptors.rows; ++r) {
    cv::Point max_loc;
    cv::minMaxLoc(m.features.descriptors.row(r), nullptr, nullptr, nullptr, &max_loc);
    axes.push_back(max_loc.x);
  }
  std::sort(axes.begin(), axes.end());
  EXPECT_EQ(axes, (std::vector<int>{0, 2, 4, 6, 8, 10}));
  EXPECT_GE(CountFrom(m, TripleSource::kPrevious), 1);
  EXPECT_GE(CountFrom(m, TripleSource::kNext), 1);
}

TEST(TripleMerge, PrefersKeepingTheCentreOnEqualRedundancy) {
  // Exact copies in all three frames: every descriptor is equally redundant (cosine 1), so
  // the neighbours' copies go first and the centre's remain.
  const GeometricFeatures same = Set({Descriptor(0), Descriptor(3), Descriptor(7)});
  const MergedFeatures m = TripleMerge(same, same, same, 3);
  ASSERT_EQ(m.features.size(), 3u);
  EXPECT_EQ(CountFrom(m, TripleSource::kCentre), 3);
}

TEST(TripleMerge, OfTheMostSimilarPairTheMoreRedundantMemberGoes) {
  // One point seen in all three frames: centre c, prev p (cos 0.99875 to c) and next q (cos
  // 0.955 to c, 0.939 to p); plus one point only prev saw and one only next saw. The top pair
  // is (c, p); without p, c still has q at 0.955, while p without c has q at only 0.939, so c
  // goes although it is the centre's. Then (p, q) is the top pair, equally redundant
  // otherwise, and prev's p goes first. The point is kept once, as q.
  const GeometricFeatures centre = Set({Descriptor(0)});
  const GeometricFeatures prev = Set({Descriptor(0, 0.05), Descriptor(12)});
  const GeometricFeatures next = Set({Descriptor(0, -0.3), Descriptor(10)});
  const MergedFeatures m = TripleMerge(prev, centre, next, 3);
  ASSERT_EQ(m.features.size(), 3u);
  EXPECT_EQ(CountFrom(m, TripleSource::kCentre), 0);
  EXPECT_EQ(CountFrom(m, TripleSource::kPrevious), 1);
  EXPECT_EQ(CountFrom(m, TripleSource::kNext), 2);
  EXPECT_NEAR(m.features.descriptors.at<float>(1, 0), std::cos(0.3), 1e-6);  // q survives
}

TEST(TripleMerge, RedundancyIsUpdatedAfterEachRemoval) {
  // A pair of near-duplicates (prev/next) and an unrelated centre descriptor: once one member
  // of the pair is removed, the other has no partner left and must stay.
  const GeometricFeatures prev = Set({Descriptor(5, 0.0)});
  const GeometricFeatures next = Set({Descriptor(5, 0.01)});
  const GeometricFeatures centre = Set({Descriptor(12)});
  const MergedFeatures m = TripleMerge(prev, centre, next, 2);
  ASSERT_EQ(m.features.size(), 2u);
  EXPECT_EQ(CountFrom(m, TripleSource::kCentre), 1);
  EXPECT_EQ(CountFrom(m, TripleSource::kPrevious) + CountFrom(m, TripleSource::kNext), 1);
}

TEST(TripleMerge, SmallUnionIsKeptWholeInFrameOrder) {
  const GeometricFeatures a = Set({Descriptor(1)}), b = Set({Descriptor(2), Descriptor(3)}), c;
  const MergedFeatures m = TripleMerge(a, b, c, 10);
  ASSERT_EQ(m.features.size(), 3u);
  EXPECT_EQ(m.source, (std::vector<TripleSource>{TripleSource::kPrevious, TripleSource::kCentre,
                                                 TripleSource::kCentre}));
  EXPECT_EQ(TripleMerge({}, {}, {}, 5).features.size(), 0u);
}

}  // namespace
}  // namespace hgi::feature

namespace hgi::feature {
namespace {

// The rule without the lazy queue: every step recomputes every redundancy.
std::vector<int> BruteForceKept(const std::vector<cv::Mat>& rows, const std::vector<int>& frame,
                                std::size_t target) {
  const int n = static_cast<int>(rows.size());
  std::vector<char> alive(rows.size(), 1);
  const auto measure = [&](int i, int except, int* partner) {
    float best = -2, next = -2;
    for (int j = 0; j < n; ++j) {
      if (!alive[j] || j == except || frame[j] == frame[i]) continue;
      const float s = static_cast<float>(rows[i].dot(rows[j]));
      if (s > best) {
        next = best;
        best = s;
        if (partner) *partner = j;
      } else if (s > next) {
        next = s;
      }
    }
    return std::make_pair(best, next);
  };
  for (int remaining = n; remaining > static_cast<int>(target); --remaining) {
    int top = -1;
    float top_value = -3;
    for (int i = 0; i < n; ++i) {
      if (!alive[i]) continue;
      const float v = measure(i, -1, nullptr).first;
      if (v > top_value) {
        top_value = v;
        top = i;
      }
    }
    int partner = -1;
    const float next = measure(top, -1, &partner).second;
    alive[partner >= 0 && measure(partner, top, nullptr).first > next ? partner : top] = 0;
  }
  std::vector<int> kept;
  for (int i = 0; i < n; ++i)
    if (alive[i]) kept.push_back(i);
  return kept;
}

TEST(TripleMerge, LazyQueueAgreesWithBruteForceOnRandomSets) {
  cv::RNG rng(17);
  for (int trial = 0; trial < 20; ++trial) {
    std::array<GeometricFeatures, 3> sets;
    std::vector<cv::Mat> rows;
    std::vector<int> frame;
    for (int k = 0; k < 3; ++k) {
      const int count = rng.uniform(5, 30);
      for (int i = 0; i < count; ++i) {
        cv::Mat d(1, kDims, CV_32F);
        rng.fill(d, cv::RNG::NORMAL, 0, 1);
        d /= cv::norm(d);
        sets[k].keypoints.emplace_back(cv::Point2f(float(i), float(k)), 8.f);
        sets[k].descriptors.push_back(d);
        rows.push_back(d);
        frame.push_back(k);
      }
    }
    const std::size_t target = static_cast<std::size_t>(rng.uniform(1, int(rows.size())));
    const MergedFeatures m = TripleMerge(sets[0], sets[1], sets[2], target);
    const std::vector<int> expected = BruteForceKept(rows, frame, target);
    ASSERT_EQ(m.features.size(), expected.size()) << "trial " << trial;
    for (std::size_t r = 0; r < expected.size(); ++r)
      EXPECT_EQ(cv::norm(m.features.descriptors.row(int(r)), rows[expected[r]], cv::NORM_INF), 0)
          << "trial " << trial << " row " << r;
  }
}

}  // namespace
}  // namespace hgi::feature
