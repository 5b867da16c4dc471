#include <gtest/gtest.h>

#include <algorithm>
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
