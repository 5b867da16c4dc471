#include "hgi/eval/association.h"

#include <gtest/gtest.h>

#include "hgi/util/error.h"

namespace hgi::eval {
namespace {

io::Trajectory WithStamps(const std::vector<double>& stamps) {
  io::Trajectory t;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    // x = index, so a pair's poses tell which input pose they came from.
    t.poses.push_back({stamps[i], geometry::SE3(Eigen::Quaterniond::Identity(),
                                                Eigen::Vector3d(static_cast<double>(i), 0, 0))});
  }
  return t;
}

TEST(Association, JitteredStampsPairWithinMaxDiff) {
  const io::Trajectory ref = WithStamps({0.0, 0.1, 0.2, 0.3, 0.4});
  const io::Trajectory est = WithStamps({0.004, 0.097, 0.2089, 0.3011});  // 0.0089 < 0.01
  const AssociatedTrajectories a = AssociateByTimestamp(ref, est);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a.reference_indices, (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(a.estimate_indices, (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_DOUBLE_EQ(a.estimate.poses[2].timestamp, 0.2089);  // the estimate keeps its stamps
  EXPECT_DOUBLE_EQ(a.reference.poses[2].timestamp, 0.2);
}

TEST(Association, StampsBeyondMaxDiffAreDroppedAndGapsSkipped) {
  const io::Trajectory ref = WithStamps({0.0, 0.1, 0.2, 0.3, 0.4, 0.5});
  // 0.115 is 0.015 away from 0.1; 0.2..0.4 is a gap in the estimate.
  const io::Trajectory est = WithStamps({0.0, 0.115, 0.5});
  const AssociatedTrajectories a = AssociateByTimestamp(ref, est);
  EXPECT_EQ(a.reference_indices, (std::vector<std::size_t>{0, 5}));
  EXPECT_EQ(a.estimate_indices, (std::vector<std::size_t>{0, 2}));
  AssociationOptions loose;
  loose.max_diff = 0.02;
  EXPECT_EQ(AssociateByTimestamp(ref, est, loose).size(), 3u);
}

TEST(Association, IteratesOverTheShorterTrajectoryLikeEvo) {
  // Reference shorter: each reference stamp picks its nearest estimate stamp. Two estimate
  // stamps near 1.0: the nearer one (index 2) is taken.
  const io::Trajectory ref = WithStamps({0.0, 1.0});
  const io::Trajectory est = WithStamps({0.0, 0.995, 1.002, 2.0});
  const AssociatedTrajectories a = AssociateByTimestamp(ref, est);
  EXPECT_EQ(a.reference_indices, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(a.estimate_indices, (std::vector<std::size_t>{0, 2}));
}

TEST(Association, DuplicateStampsTakeTheFirstAndMayRepeat) {
  // The estimate (shorter) is matched into the reference, which holds 0.1 twice: the first of
  // the equal stamps wins. Two estimate stamps both nearest to reference 0.2 both pair with it,
  // as evo does.
  const io::Trajectory ref = WithStamps({0.0, 0.1, 0.1, 0.2, 0.3, 0.4});
  const io::Trajectory est = WithStamps({0.1, 0.198, 0.203});
  const AssociatedTrajectories a = AssociateByTimestamp(ref, est);
  EXPECT_EQ(a.reference_indices, (std::vector<std::size_t>{1, 3, 3}));
  EXPECT_EQ(a.estimate_indices, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(Association, EqualDistanceTieKeepsTheEarlierStamp) {
  const io::Trajectory ref = WithStamps({0.0, 0.25, 0.5, 1.0});
  const io::Trajectory est = WithStamps({0.375});
  AssociationOptions options;
  options.max_diff = 0.2;
  // 0.375 is exactly between 0.25 and 0.5 (all binary fractions): the first index wins.
  EXPECT_EQ(AssociateByTimestamp(ref, est, options).reference_indices,
            (std::vector<std::size_t>{1}));
}

TEST(Association, OffsetShiftsTheEstimate) {
  const io::Trajectory ref = WithStamps({10.0, 10.1, 10.2});
  const io::Trajectory est = WithStamps({0.0, 0.1, 0.2, 0.3});
  AssociationOptions options;
  options.offset = 10.0;
  const AssociatedTrajectories a = AssociateByTimestamp(ref, est, options);
  EXPECT_EQ(a.estimate_indices, (std::vector<std::size_t>{0, 1, 2}));
  // Same result when the estimate is the shorter trajectory (the offset is applied inversely).
  const io::Trajectory est_short = WithStamps({0.0, 0.1});
  EXPECT_EQ(AssociateByTimestamp(ref, est_short, options).reference_indices,
            (std::vector<std::size_t>{0, 1}));
}

TEST(Association, UnsortedStampsStillFindTheNearest) {
  const io::Trajectory ref = WithStamps({0.3, 0.1, 0.2, 0.0, 0.5});
  const io::Trajectory est = WithStamps({0.0, 0.2});
  EXPECT_EQ(AssociateByTimestamp(ref, est).reference_indices, (std::vector<std::size_t>{3, 2}));
}

TEST(Association, NoOverlapThrowsAClearInputError) {
  const io::Trajectory ref = WithStamps({0.0, 0.1});
  const io::Trajectory est = WithStamps({5.0, 5.1});
  try {
    AssociateByTimestamp(ref, est);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no overlapping timestamps"), std::string::npos);
  }
}

TEST(Association, IndexPairingNeedsEqualLengths) {
  io::Trajectory ref = WithStamps({0, 1, 2});
  io::Trajectory est = WithStamps({0, 1});
  ref.has_timestamps = est.has_timestamps = false;
  try {
    Associate(ref, est);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mismatched trajectory lengths"), std::string::npos);
  }
  est = WithStamps({7, 8, 9});  // stamps ignored when one side has none
  est.has_timestamps = true;
  const AssociatedTrajectories a = Associate(ref, est);
  EXPECT_FALSE(a.by_timestamp);
  EXPECT_EQ(a.size(), 3u);
}

}  // namespace
}  // namespace hgi::eval
