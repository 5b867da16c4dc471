#include <gtest/gtest.h>

#include "hgi/bow/training.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/place/bow_place_recognizer.h"
#include "hgi/slam/place/descriptor_place_recognizer.h"
#include "hgi/slam/system.h"
#include "hgi/slam/testing/box_world.h"
#include "hgi/slam/testing/frames_as_they_are.h"

namespace hgi::slam {
namespace {

constexpr std::uint64_t kTrees = 3;  // vocabularies (k-means seeds) the matching claim is over

// Features grouped at depth 2 (100 nodes), as ORB-SLAM2's 4 levels up in its L 6 vocabulary.
BowPlaceSettings TestSettings() {
  BowPlaceSettings s;
  s.feature_levels_up = 1;
  return s;
}

// A small ORB vocabulary (k 10, L 3) trained on renders of the test world.
// A small vocabulary trained on the box world's frames with the given k-means seed.
std::shared_ptr<const bow::OrbVocabulary> TrainTestVocabulary(const testing::BoxWorld& world,
                                                              std::uint64_t seed) {
  const feature::OrbExtractor extractor;
  std::vector<cv::Mat> descriptors;
  const auto path = testing::ForwardTrajectory(80);
  for (std::size_t i = 0; i < path.size(); i += 10)
    descriptors.push_back(
        extractor.extract(world.render(testing::TestCamera(), path[i])).descriptors);
  bow::TrainingSettings settings;
  settings.branching = 10;
  settings.depth = 3;
  settings.threads = 1;
  settings.seed = seed;
  return std::make_shared<const bow::OrbVocabulary>(
      bow::TrainVocabulary<bow::BinaryDescriptor256>(descriptors, settings));
}

std::shared_ptr<const bow::OrbVocabulary> TestVocabulary(const testing::BoxWorld& world) {
  static const auto vocabulary = TrainTestVocabulary(world, 1);
  return vocabulary;
}

TEST(BowPlaceRecognizer, RelocalisesAfterADroppedStretchOfFrames) {
  static const testing::BoxWorld world;
  const auto cam = testing::TestCamera();
  System system(cam, testing::FramesAsTheyAre(), SystemOptions{true},
                std::make_unique<BowPlaceRecognizer>(TestVocabulary(world), TestSettings()));
  EXPECT_NE(system.place().name().find("bag of words"), std::string::npos);
  // Forward 80 frames, five covered frames, then back at frame 50's pose driving on.
  const auto path = testing::ForwardTrajectory(80);
  std::vector<std::optional<geometry::SE3>> truth;
  for (int i = 0; i < 80; ++i) truth.emplace_back(path[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 5; ++i) truth.emplace_back(std::nullopt);
  for (int i = 50; i < 80; ++i) truth.emplace_back(path[static_cast<std::size_t>(i)]);
  std::vector<FrameRecord> records;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const cv::Mat image = truth[i] ? world.render(cam, *truth[i])
                                   : cv::Mat(cam.height, cam.width, CV_8U, cv::Scalar(0));
    records.push_back(system.track(image, 0.1 * static_cast<double>(i)));
  }
  system.shutdown();
  EXPECT_GE(system.tracking().relocalizations(), 1);
  EXPECT_GT(system.place().size(), 5u);  // keyframes sit in the database
  int ok_after_gap = 0;
  for (std::size_t i = 85; i < records.size(); ++i)
    ok_after_gap += records[i].state == TrackingState::kOk;
  EXPECT_GE(ok_after_gap, static_cast<int>(records.size()) - 85 - 2);
  // The relocalised poses agree with the ones tracked the first time through (same scale).
  const auto trajectory = system.frameTrajectory();
  std::map<std::uint64_t, geometry::SE3> pose_of;
  for (const auto& p : trajectory)
    if (!p.lost) pose_of[p.frame_id] = p.T_wc;
  ASSERT_TRUE(pose_of.count(60) && pose_of.count(95));  // frame 95 shows frame 60's pose again
  const double scale = (pose_of[60].translation() - pose_of[50].translation()).norm() /
                       (path[60].translation() - path[50].translation()).norm();
  EXPECT_LT((pose_of[95].translation() - pose_of[60].translation()).norm(), 0.05 * 2.5 * scale);
}

TEST(BowPlaceRecognizer, KeyFrameMatchingFindsMostExhaustiveMatches) {
  static const testing::BoxWorld world;
  const auto vocabulary = TestVocabulary(world);
  const auto cam = testing::TestCamera();
  const feature::OrbExtractor extractor;
  const auto geometry = CameraGeometry::Create(cam, extractor);
  const auto path = testing::ForwardTrajectory(10);
  Frame f0(0, 0, extractor.extract(world.render(cam, path[0])), geometry);
  f0.T_cw = path[0].inverse();
  // Every keypoint of the keyframe gets a (dummy) map point so that it can be matched.
  auto kf = std::make_shared<KeyFrame>(0, f0);
  for (std::size_t i = 0; i < kf->size(); ++i)
    kf->addMapPoint(std::make_shared<MapPoint>(i, Eigen::Vector3d(0, 0, 1), kf), i);
  const BowPlaceRecognizer bow_place(vocabulary, TestSettings());
  bow_place.describe(*kf);
  const auto features = extractor.extract(world.render(cam, path[2]));
  Frame a(1, 0.1, features, geometry);
  Frame b = a;
  const int with_bow = bow_place.matchKeyFrame(*kf, a, 0.75f, true);
  const int exhaustive = DescriptorPlaceRecognizer().matchKeyFrame(*kf, b, 0.75f, true);
  // How many matches share a node depends on the tree as much as on the features, and one
  // seeded tree of this small vocabulary can split many of them: the claim is for the median
  // over a few trees.
  std::vector<int> per_tree{with_bow};
  for (std::uint64_t seed = 2; seed <= kTrees; ++seed) {
    auto other_kf = std::make_shared<KeyFrame>(0, f0);
    for (std::size_t i = 0; i < other_kf->size(); ++i)
      other_kf->addMapPoint(std::make_shared<MapPoint>(i, Eigen::Vector3d(0, 0, 1), other_kf), i);
    const BowPlaceRecognizer other(TrainTestVocabulary(world, seed), TestSettings());
    other.describe(*other_kf);
    Frame c(1, 0.1, features, geometry);
    per_tree.push_back(other.matchKeyFrame(*other_kf, c, 0.75f, true));
  }
  std::nth_element(per_tree.begin(), per_tree.begin() + kTrees / 2, per_tree.end());
  const int median = per_tree[kTrees / 2];
  std::printf(
      "keyframe-to-frame matches: %d with the vocabulary (median of %d trees %d), %d "
      "exhaustive\n",
      with_bow, static_cast<int>(kTrees), median, exhaustive);
  EXPECT_GT(median, exhaustive / 3);
  // A match is right when the keyframe keypoint's scene point projects onto the frame keypoint.
  const auto precision = [&](const Frame& frame) {
    int right = 0, total = 0;
    for (std::size_t i = 0; i < frame.size(); ++i) {
      if (!frame.map_points[i]) continue;
      const std::size_t k = frame.map_points[i]->id;
      const cv::Point2f& p = kf->keypoints[k].pt;
      const double depth = world.depth(cam, path[0], p.x, p.y);
      const Eigen::Vector3d X =
          path[0] * (depth * Eigen::Vector3d((p.x - cam.cx) / cam.fx, (p.y - cam.cy) / cam.fy, 1));
      const Eigen::Vector2d q = geometry->project(path[2].inverse() * X);
      right += (q - Eigen::Vector2d(frame.keypoints[i].pt.x, frame.keypoints[i].pt.y)).norm() < 3.0;
      ++total;
    }
    return static_cast<double>(right) / std::max(total, 1);
  };
  std::printf("precision: %.3f with the vocabulary, %.3f exhaustive\n", precision(a), precision(b));
  EXPECT_GT(precision(a), 0.9);
}

}  // namespace
}  // namespace hgi::slam
