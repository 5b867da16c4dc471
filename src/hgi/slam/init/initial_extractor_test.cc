// The initial extractor (OrbSettings::initial_feature_factor, ORB-SLAM2's mpIniORBextractor):
// frames extracted while the map does not exist carry up to twice the features, the frames
// tracked after it the normal count.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "hgi/feature/orb_extractor.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/system.h"
#include "hgi/slam/testing/box_world.h"
#include "hgi/slam/testing/frames_as_they_are.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::slam {
namespace {

struct Counts {
  std::vector<FrameRecord> records;
  std::size_t first_keyframe_keypoints = 0;
};

Counts RunForward(const SlamSettings& settings, int frames) {
  static const testing::BoxWorld box;
  const geometry::PinholeCamera cam = testing::TestCamera();
  System system(cam, settings, SystemOptions{true});
  Counts out;
  for (const auto& T : testing::ForwardTrajectory(frames))
    out.records.push_back(system.track(box.render(cam, T), 0.1 * out.records.size()));
  system.shutdown();
  for (const auto& keyframe : system.map().keyFrames())
    if (keyframe->id == 0) out.first_keyframe_keypoints = keyframe->size();
  return out;
}

TEST(InitialExtractor, FramesBeforeTheMapCarryTwiceTheFeatures) {
  // Fewer features than the rendered box offers, so both extractors are limited by their count.
  constexpr int kFeatures = 500;
  SlamSettings settings = testing::FramesAsTheyAre();
  settings.orb.num_features = kFeatures;
  ASSERT_EQ(settings.orb.initial_feature_factor, 2.0);  // ORB-SLAM2's 2*nFeatures
  const Counts c = RunForward(settings, 30);
  int before = 0, after = 0;
  for (const FrameRecord& r : c.records) {
    const bool initialising =
        r.state == TrackingState::kNotInitialized || r.method == "initialization";
    if (initialising) {
      ++before;
      EXPECT_GT(r.keypoints, 1.8 * kFeatures) << "frame " << r.frame_id << ": " << r.status;
      EXPECT_LE(r.keypoints, 2 * kFeatures) << "frame " << r.frame_id;
    } else {
      ++after;
      EXPECT_GT(r.keypoints, 0.9 * kFeatures) << "frame " << r.frame_id;
      EXPECT_LE(r.keypoints, kFeatures) << "frame " << r.frame_id;
      EXPECT_EQ(r.state, TrackingState::kOk) << "frame " << r.frame_id;
    }
  }
  EXPECT_GE(before, 2) << "the reference and the initialising frame";
  EXPECT_GT(after, 20) << "the map must be initialised early";
  // The map's first keyframe is the initialiser's reference frame, with its features.
  EXPECT_GT(c.first_keyframe_keypoints, static_cast<std::size_t>(1.8 * kFeatures));

  // Factor 1: one extractor throughout, as before the initial extractor.
  settings.orb.initial_feature_factor = 1.0;
  for (const FrameRecord& r : RunForward(settings, 8).records)
    EXPECT_LE(r.keypoints, kFeatures) << "frame " << r.frame_id;
}

TEST(InitialExtractor, RealKittiFrameGivesTheExtraFeatures) {
  // The FAST thresholds (20, then 7 per cell) and the quadtree find the extra corners in a real
  // frame: the initial extractor is not capped by the image's corners.
  HGI_REQUIRE_DATA(path, "kitti_frames/kitti06-12.png");
  const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
  const feature::OrbSettings orb;
  const auto normal = feature::OrbExtractor(orb).extract(img).keypoints.size();
  const auto initial =
      feature::OrbExtractor(orb.initialExtractorSettings()).extract(img).keypoints.size();
  std::printf("KITTI 06 frame 12: %zu keypoints, %zu with the initial extractor\n", normal,
              initial);
  EXPECT_EQ(orb.initialExtractorSettings().num_features, 2 * orb.num_features);
  EXPECT_GT(initial, static_cast<std::size_t>(1.7 * static_cast<double>(normal)));
}

TEST(InitialExtractor, FactorIsASetting) {
  const auto read = [](const std::string& value) {
    return SlamSettings::FromSettings(io::Settings::FromString(
        "%YAML:1.0\nORBextractor.nFeatures: 1000\nORBextractor.initialFeatureFactor: " + value +
        "\n"));
  };
  EXPECT_EQ(read("1").orb.initialExtractorSettings().num_features, 1000);
  EXPECT_EQ(read("1.5").orb.initialExtractorSettings().num_features, 1500);
  EXPECT_THROW(read("0.5"), InputError);
}

}  // namespace
}  // namespace hgi::slam
