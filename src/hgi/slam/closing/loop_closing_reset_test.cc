// A map reset with keyframes queued for loop closing (threaded): the queue is dropped, the
// source forgets its state, and no keyframe of the old map reaches detection afterwards.
#include <gtest/gtest.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/feature/orb_extractor.h"
#include "hgi/sim/simulator.h"
#include "hgi/slam/closing/loop_closing.h"
#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/mapping/local_mapping.h"
#include "hgi/slam/place/descriptor_place_recognizer.h"
#include "hgi/slam/system.h"
#include "hgi/slam/testing/box_world.h"
#include "hgi/slam/testing/frames_as_they_are.h"
#include "hgi/slam/testing/small_loop.h"

namespace hgi::slam {
namespace {

// What loop closing asked a source about, shared with the test (the source itself is owned
// by loop closing). `gate_first` holds the first keyframe inside the source until opened.
struct SourceLog {
  std::mutex mutex;
  std::condition_variable changed;
  bool gate_first = false, inside = false, open = false;
  std::vector<std::weak_ptr<KeyFrame>> seen;
  std::vector<std::uint64_t> seen_frames;
  std::vector<int> seen_epoch;  ///< resets before each keyframe was seen
  int resets = 0;

  void see(const std::shared_ptr<KeyFrame>& kf) {
    std::unique_lock lock(mutex);
    seen.push_back(kf);
    seen_frames.push_back(kf->frame_id);
    seen_epoch.push_back(resets);
    if (gate_first && seen.size() == 1) {
      inside = true;
      changed.notify_all();
      changed.wait(lock, [&] { return open; });
    }
  }
};

class RecordingSource : public LoopCandidateSource {
 public:
  explicit RecordingSource(std::shared_ptr<SourceLog> log) : log_(std::move(log)) {}
  std::string name() const override { return "recording"; }
  std::vector<LoopCandidate> candidates(const std::shared_ptr<KeyFrame>& kf) override {
    log_->see(kf);
    return {};
  }
  void skipped(const std::shared_ptr<KeyFrame>& kf) override { log_->see(kf); }
  void reset() override {
    std::lock_guard lock(log_->mutex);
    ++log_->resets;
  }

 private:
  std::shared_ptr<SourceLog> log_;
};

std::vector<std::shared_ptr<KeyFrame>> KeyFrames(Map& map, int n) {
  static const feature::OrbExtractor extractor;
  const auto camera = CameraGeometry::Create(testing::TestCamera(), extractor);
  std::vector<std::shared_ptr<KeyFrame>> out;
  for (int k = 0; k < n; ++k) {
    feature::OrbFeatures f;
    f.keypoints.emplace_back(cv::Point2f(100, 100), 31.0f, 0.0f, 0.0f, 0);
    f.descriptors = cv::Mat(1, 32, CV_8U, cv::Scalar(k));
    Frame frame(static_cast<std::uint64_t>(k), static_cast<double>(k), f, camera);
    out.push_back(std::make_shared<KeyFrame>(map.newKeyFrameId(), frame));
    map.addKeyFrame(out.back());
  }
  return out;
}

TEST(LoopClosingReset, DropsTheQueuedKeyFramesOfTheOldMap) {
  Map map;
  DescriptorPlaceRecognizer place;
  LocalMapping mapping(MappingSettings{}, MatcherSettings{}, BundleAdjustmentSettings{}, map,
                       place);
  auto log = std::make_shared<SourceLog>();
  log->gate_first = true;
  LoopClosing closing(LoopClosingSettings{}, MatcherSettings{}, BundleAdjustmentSettings{}, map,
                      place, mapping, std::make_unique<RecordingSource>(log));
  closing.startThread();
  auto kfs = KeyFrames(map, 5);
  // The thread holds keyframe 0 inside the source; 1-4 wait in the queue.
  closing.insertKeyFrame(kfs[0]);
  {
    std::unique_lock lock(log->mutex);
    log->changed.wait(lock, [&] { return log->inside; });
  }
  for (std::size_t k = 1; k < kfs.size(); ++k) closing.insertKeyFrame(kfs[k]);
  EXPECT_EQ(closing.queued(), 4u);

  closing.requestReset();
  EXPECT_EQ(closing.queued(), 0u);
  {
    std::lock_guard lock(log->mutex);
    log->open = true;
  }
  log->changed.notify_all();
  closing.finishReset();  // waits for keyframe 0 to leave the source
  EXPECT_EQ(log->resets, 1);

  // The old map goes; a keyframe of the new one is processed as usual.
  map.clear();
  std::vector<std::weak_ptr<KeyFrame>> old(kfs.begin(), kfs.end());
  kfs.clear();
  auto fresh = KeyFrames(map, 1);
  closing.insertKeyFrame(fresh[0]);
  closing.stopThread();
  ASSERT_EQ(log->seen.size(), 2u);
  EXPECT_EQ(log->seen_epoch[0], 0);
  EXPECT_EQ(log->seen_epoch[1], 1);
  EXPECT_EQ(log->seen[1].lock(), fresh[0]);
  // Loop closing keeps no reference to a keyframe of the old map.
  for (std::size_t k = 0; k < old.size(); ++k) EXPECT_TRUE(old[k].expired()) << "keyframe " << k;
}

struct LostMap {
  bool reset = false;
  std::uint64_t reset_frame = 0;
  std::size_t keyframes_when_lost = 0;
  std::shared_ptr<SourceLog> log;
};

// Threaded system: the small rendered loop until the map has `keyframes` keyframes, then blank
// frames until tracking, lost, resets the map (or 10 blank frames pass).
LostMap LoseTheMapAt(std::size_t keyframes) {
  sim::SimSettings sim_settings;
  sim_settings.seed = 1;
  sim_settings.threads = 1;
  const sim::Simulator sim(sim::MakeShapeTrajectory(testing::SmallLoop()), testing::HalfKitti(),
                           sim_settings);
  LostMap out;
  out.log = std::make_shared<SourceLog>();
  System system(testing::HalfKitti(), testing::FramesAsTheyAre(), SystemOptions{false}, nullptr,
                std::make_unique<RecordingSource>(out.log));
  auto context = sim.makeContext();
  const auto& truth = sim.groundTruth().poses;
  std::size_t i = 0;
  for (; i < sim.frameCount() && system.map().numKeyFrames() < keyframes; ++i)
    system.track(sim.render(i, context.get()), truth[i].timestamp);
  out.keyframes_when_lost = system.map().numKeyFrames();
  const cv::Mat blank =
      cv::Mat::zeros(testing::HalfKitti().height, testing::HalfKitti().width, CV_8U);
  for (int k = 0; k < 10 && !out.reset; ++k, ++i) {
    const FrameRecord r = system.track(blank, truth[i].timestamp);
    out.reset = r.map_reset;
    out.reset_frame = r.frame_id;
  }
  EXPECT_EQ(system.loopClosing()->queued(), 0u);
  system.shutdown();
  return out;
}

TEST(LoopClosingReset, TrackingLostEarlyResetsLoopClosingToo) {
  const LostMap lost = LoseTheMapAt(3);
  ASSERT_GE(lost.keyframes_when_lost, 3u) << "the small loop did not initialise";
  ASSERT_TRUE(lost.reset) << "blank frames did not reset the map";
  std::lock_guard lock(lost.log->mutex);
  EXPECT_EQ(lost.log->resets, 1);
  // Every keyframe the source saw after the reset belongs to the new map.
  for (std::size_t k = 0; k < lost.log->seen.size(); ++k)
    if (lost.log->seen_epoch[k] > 0) {
      EXPECT_GT(lost.log->seen_frames[k], lost.reset_frame);
    }
}

TEST(LoopClosingReset, AMapOfFewerThanTenKeyFramesLostIsResetAsORBSLAM3Does) {
  // ORB-SLAM2 kept a lost map of 6 to 9 keyframes and waited for a relocalisation that a car
  // driving on never gets; ORB-SLAM3 (Tracking.resetMaxKeyFrames 9) starts again.
  EXPECT_EQ(TrackingSettings{}.reset_max_keyframes, 9);
  const LostMap lost = LoseTheMapAt(7);
  ASSERT_GE(lost.keyframes_when_lost, 7u) << "the small loop made too few keyframes";
  ASSERT_LE(lost.keyframes_when_lost, 9u);
  EXPECT_TRUE(lost.reset) << "a lost map of " << lost.keyframes_when_lost << " keyframes was kept";
}

}  // namespace
}  // namespace hgi::slam
