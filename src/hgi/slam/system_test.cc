#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hgi/eval/alignment.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/mapping/local_mapping.h"
#include "hgi/slam/system.h"
#include "hgi/slam/testing/box_world.h"
#include "hgi/slam/testing/frames_as_they_are.h"

namespace hgi::slam {
namespace {

struct RunResult {
  std::vector<FrameRecord> records;
  std::vector<TrajectoryPoint> trajectory;
  double ate = -1, length = 0;
  int tracked = 0, lost = 0, relocalizations = 0;
  std::size_t keyframes = 0;
  std::size_t keyframes_before_gap = 0;  ///< map keyframes when the first black frame came
  std::vector<RelocalizationAttempt> relocalization_log;
  std::vector<std::uint64_t> withdrawn_frames;
};

// Frame i of the run shows ground-truth pose truth[i] (a black image when the pose is null).
// world_of[i], when given and not null, is the world frame i is rendered in (the box by default).
RunResult RunSystem(const std::vector<std::optional<geometry::SE3>>& truth, bool sequential,
                    const geometry::PinholeCamera& cam = testing::TestCamera(),
                    const SlamSettings& settings = testing::FramesAsTheyAre(),
                    const std::vector<const testing::BoxWorld*>& world_of = {}) {
  static const testing::BoxWorld box;
  RunResult out;
  System system(cam, settings, SystemOptions{sequential});
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const testing::BoxWorld& world = i < world_of.size() && world_of[i] ? *world_of[i] : box;
    const cv::Mat image = truth[i] ? world.render(cam, *truth[i])
                                   : cv::Mat(cam.height, cam.width, CV_8U, cv::Scalar(0));
    if (!truth[i] && out.keyframes_before_gap == 0)
      out.keyframes_before_gap = system.map().numKeyFrames();
    out.records.push_back(system.track(image, 0.1 * static_cast<double>(i)));
  }
  system.shutdown();
  out.trajectory = system.frameTrajectory();
  out.keyframes = system.map().numKeyFrames();
  out.relocalizations = system.tracking().relocalizations();
  out.relocalization_log = system.tracking().relocalizationLog();
  out.withdrawn_frames = system.tracking().withdrawnFrames();
  for (const auto& r : out.records) {
    out.tracked += r.state == TrackingState::kOk;
    out.lost += r.state == TrackingState::kLost;
  }
  std::vector<Eigen::Vector3d> estimated, reference;
  for (const auto& p : out.trajectory) {
    if (p.lost || !truth[p.frame_id]) continue;
    estimated.push_back(p.T_wc.translation());
    reference.push_back(truth[p.frame_id]->translation());
  }
  if (estimated.size() > 2) {
    const geometry::Sim3 S = eval::Umeyama(estimated, reference, true);
    double sum = 0;
    for (std::size_t i = 0; i < estimated.size(); ++i)
      sum += (reference[i] - S * estimated[i]).squaredNorm();
    out.ate = std::sqrt(sum / static_cast<double>(estimated.size()));
    for (std::size_t i = 1; i < reference.size(); ++i)
      out.length += (reference[i] - reference[i - 1]).norm();
  }
  std::printf(
      "%zu frames: %d tracked, %d lost, %d relocalisations, %zu keyframes, ATE %.4f m over %.1f m "
      "(%.2f%%)\n",
      truth.size(), out.tracked, out.lost, out.relocalizations, out.keyframes, out.ate, out.length,
      100 * out.ate / std::max(out.length, 1e-9));
  return out;
}

std::vector<std::optional<geometry::SE3>> Forward(int frames) {
  std::vector<std::optional<geometry::SE3>> truth;
  for (const auto& T : testing::ForwardTrajectory(frames)) truth.emplace_back(T);
  return truth;
}

TEST(System, TracksARenderedSequenceEndToEnd) {
  const RunResult r = RunSystem(Forward(120), true);
  // Initialised early, then never lost.
  ASSERT_GT(r.tracked, 100);
  EXPECT_EQ(r.lost, 0);
  EXPECT_GE(r.keyframes, 5u);
  EXPECT_GT(r.ate, 0);
  EXPECT_LT(r.ate, 0.01 * r.length);  // under 1% of the distance travelled
}

TEST(System, SequentialRunsAreReproducible) {
  const RunResult a = RunSystem(Forward(40), true);
  const RunResult b = RunSystem(Forward(40), true);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i)
    EXPECT_EQ(a.trajectory[i].T_wc.matrix(), b.trajectory[i].T_wc.matrix()) << "frame " << i;
}

TEST(System, RelocalisesAfterADroppedStretchOfFrames) {
  // Forward 80 frames, then the camera is covered for 5 frames and reappears where it was at
  // frame 50, driving on: tracking is lost and must come back by relocalisation.
  const auto path = testing::ForwardTrajectory(80);
  std::vector<std::optional<geometry::SE3>> truth;
  for (int i = 0; i < 80; ++i) truth.emplace_back(path[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 5; ++i) truth.emplace_back(std::nullopt);
  for (int i = 50; i < 80; ++i) truth.emplace_back(path[static_cast<std::size_t>(i)]);
  // At the sequence's 10 fps the map's 20-odd keyframes exceed mMaxFrames (10): the
  // relocalisation goes through its 10-frame trial and must be trusted.
  SlamSettings settings = testing::FramesAsTheyAre();
  settings.fps = 10;
  const RunResult r = RunSystem(truth, true, testing::TestCamera(), settings);
  EXPECT_GE(r.relocalizations, 1);
  EXPECT_TRUE(r.withdrawn_frames.empty());
  EXPECT_TRUE(std::any_of(r.relocalization_log.begin(), r.relocalization_log.end(),
                          [](const auto& a) { return a.outcome == "trusted"; }));
  EXPECT_EQ(r.records.back().state, TrackingState::kOk);
  int lost_after_gap = 0;
  for (std::size_t i = 85; i < r.records.size(); ++i)
    lost_after_gap += r.records[i].state != TrackingState::kOk;
  EXPECT_LE(lost_after_gap, 2) << "relocalisation should succeed on the first frames back";
  EXPECT_LT(r.ate, 0.01 * r.length);
}

TEST(System, WithdrawsARelocalisationInANeverMappedPlace) {
  // Forward 60 frames through the mapped box, the camera covered for 5 frames, then a
  // never-mapped place (another box, other textures) whose first view happens to look exactly
  // like frame 40 of the map: the look-alike relocalises, the next frames do not track, so the
  // relocalisation is withdrawn in its trial and the camera stays lost.
  const auto path = testing::ForwardTrajectory(60);
  std::vector<std::optional<geometry::SE3>> truth;
  for (int i = 0; i < 60; ++i) truth.emplace_back(path[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 5; ++i) truth.emplace_back(std::nullopt);
  const std::size_t look_alike = truth.size();
  testing::BoxWorldSettings elsewhere_settings;
  elsewhere_settings.seed = 8;
  static const testing::BoxWorld elsewhere(elsewhere_settings);
  // Up to the look-alike view the mapped box, then the other one.
  std::vector<const testing::BoxWorld*> world_of(truth.size() + 1, nullptr);
  truth.emplace_back(path[40]);
  for (int i = 41; i < 55; ++i) {
    truth.emplace_back(path[static_cast<std::size_t>(i)]);
    world_of.push_back(&elsewhere);
  }
  for (const int trial : {0, 5}) {
    SlamSettings settings = testing::FramesAsTheyAre();
    settings.fps = 10;  // mMaxFrames 10: the map's 20-odd keyframes get a trial
    settings.relocalization.trial_frames = trial;
    const RunResult r = RunSystem(truth, true, testing::TestCamera(), settings, world_of);
    ASSERT_GE(r.relocalizations, 1);
    ASSERT_EQ(r.records[look_alike].relocalized, true) << "the look-alike view relocalises";
    const auto& log = r.relocalization_log;
    const auto accepted = std::find_if(log.begin(), log.end(), [&](const auto& a) {
      return a.frame_id == look_alike && a.final_inliers >= 50;
    });
    ASSERT_NE(accepted, log.end());
    bool posed_after_gap = false;
    for (const auto& p : r.trajectory) posed_after_gap |= p.frame_id >= look_alike && !p.lost;
    if (trial == 0) {
      // ORB-SLAM2's rule keeps it: the look-alike frame is posed.
      EXPECT_EQ(accepted->outcome, "trusted");
      EXPECT_TRUE(posed_after_gap);
    } else {
      EXPECT_EQ(accepted->outcome, "withdrawn");
      EXPECT_FALSE(posed_after_gap) << "no frame after the gap may keep a pose";
      ASSERT_FALSE(r.withdrawn_frames.empty());
      EXPECT_EQ(r.withdrawn_frames.front(), look_alike);
      EXPECT_EQ(r.keyframes, r.keyframes_before_gap) << "nothing reached the map";
    }
  }
}

class UpsampledSystem : public ::testing::TestWithParam<double> {};

TEST_P(UpsampledSystem, FramesAreTrackedInTheInputCamera) {
  // Small frames enlarged before extraction (a whole and a fractional factor): the camera is
  // scaled with them inside, and the poses come out in the input camera's world unchanged.
  SlamSettings settings;
  settings.image_upsample = GetParam();
  const RunResult r = RunSystem(Forward(60), true, testing::TestCamera(320, 240), settings);
  EXPECT_GT(r.tracked, 45);
  EXPECT_EQ(r.lost, 0);
  EXPECT_LT(r.ate, 0.01 * r.length);
}

INSTANTIATE_TEST_SUITE_P(Factors, UpsampledSystem, ::testing::Values(2.0, 1.5));

TEST(System, ThreadedPipelineTracksTheSequence) {
  // Local mapping in its own thread (run under ThreadSanitizer in CI, see docs/SLAM.md).
  const RunResult r = RunSystem(Forward(60), false);
  EXPECT_GT(r.tracked, 45);
  EXPECT_LT(r.ate, 0.02 * r.length);
}

}  // namespace
}  // namespace hgi::slam
