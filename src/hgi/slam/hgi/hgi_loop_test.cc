// The HGI thread inside SLAM: the frame feed's queue and skip policy, the mapping of HGI
// matches to keyframes, the ORB fallback, and a small rendered loop closed end to end by the
// HGI source (model-free features, SIFT and spectral-residual saliency, so it runs anywhere).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <random>
#include <thread>

#include "hgi/bow/training.h"
#include "hgi/eval/alignment.h"
#include "hgi/feature/orb_extractor.h"
#include "hgi/loop/loop_settings.h"
#include "hgi/sim/shapes.h"
#include "hgi/sim/simulator.h"
#include "hgi/sim/source.h"
#include "hgi/slam/closing/loop_closing.h"
#include "hgi/slam/closing/orb_loop_source.h"
#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/hgi/hgi_frame_feed.h"
#include "hgi/slam/hgi/hgi_loop_source.h"
#include "hgi/slam/hgi/hgi_loop_thread.h"
#include "hgi/slam/hgi/hgi_settings.h"
#include "hgi/slam/hgi/hgi_thread_factory.h"
#include "hgi/slam/place/bow_place_recognizer.h"
#include "hgi/slam/system.h"
#include "hgi/slam/testing/box_world.h"
#include "hgi/slam/testing/frames_as_they_are.h"
#include "hgi/slam/testing/small_loop.h"
#include "hgi/util/error.h"

namespace hgi::slam {
namespace {

// ---- the frame feed ----

cv::Mat Gray(int value) { return cv::Mat(8, 8, CV_8U, cv::Scalar(value)); }

void PushFrames(HgiFrameFeed& feed, std::size_t first, std::size_t last) {
  for (std::size_t i = first; i <= last; ++i)
    feed.push({i, 0.1 * static_cast<double>(i), Gray(static_cast<int>(i))});
}

TEST(HgiFrameFeed, AFullQueueDropsWholeTriplesAndCountsThem) {
  HgiFrameFeed feed(2);
  PushFrames(feed, 0, 11);  // four triples, nobody consuming
  EXPECT_EQ(feed.queuedTriples(), 2u);
  EXPECT_EQ(feed.skippedTriples(), 2u);
  EXPECT_EQ(feed.maxQueuedTriples(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    const auto triple = feed.tryPop();
    ASSERT_TRUE(triple);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(triple->frames[k].index, 3 * t + k);  // whole, in order
      EXPECT_EQ(triple->frames[k].gray.at<std::uint8_t>(0, 0), 3 * t + k);
    }
    EXPECT_EQ(triple->centre().index, 3 * t + 1);
  }
  // Room again: the next triple is queued, not skipped.
  PushFrames(feed, 12, 14);
  EXPECT_EQ(feed.skippedTriples(), 2u);
  ASSERT_EQ(feed.queuedTriples(), 1u);
  EXPECT_EQ(feed.tryPop()->frames[0].index, 12u);
}

TEST(HgiFrameFeed, StartsAtATripleBoundaryAndDropsABrokenTriple) {
  HgiFrameFeed feed(4);
  PushFrames(feed, 1, 5);     // joins mid-triple: 1, 2 wait for the triple 3, 4, 5
  PushFrames(feed, 6, 7);     // 8 never comes ...
  PushFrames(feed, 9, 11);    // ... so 6, 7 are dropped, 9-11 is whole
  ASSERT_EQ(feed.queuedTriples(), 2u);
  EXPECT_EQ(feed.tryPop()->frames[0].index, 3u);
  EXPECT_EQ(feed.tryPop()->frames[0].index, 9u);
  EXPECT_EQ(feed.skippedTriples(), 0u);  // nothing dropped for lack of room
}

TEST(HgiFrameFeed, TrackingNeverWaitsForABusyHgiThread) {
  HgiFrameFeed feed(1);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::promise<void> took_first;
  std::size_t consumed = 0;
  std::thread hgi([&] {
    auto first = feed.pop();  // the first triple, then busy until released
    took_first.set_value();
    released.wait();
    consumed += first.has_value();
    while (feed.pop()) ++consumed;
  });
  PushFrames(feed, 0, 2);
  took_first.get_future().wait();
  PushFrames(feed, 3, 299);  // 99 more triples while the HGI thread is busy: no wait
  EXPECT_EQ(feed.queuedTriples(), 1u);
  EXPECT_EQ(feed.skippedTriples(), 98u);
  release.set_value();
  feed.close();
  hgi.join();
  EXPECT_EQ(consumed, 2u);
}

// ---- keyframe mapping and fallback ----

std::shared_ptr<const CameraGeometry> Camera() {
  static const feature::OrbExtractor extractor;
  return CameraGeometry::Create(testing::TestCamera(), extractor);
}

// Keyframe k at time k seconds; k and k+1 share 20 points (a covisibility chain).
struct ChainMap {
  static constexpr int kKeyFrames = 10;
  Map map;
  std::vector<std::shared_ptr<KeyFrame>> kfs;
  ChainMap() {
    std::vector<cv::Point2f> pixels;
    for (int i = 0; i < 40; ++i) pixels.emplace_back(10.0f + 15.0f * static_cast<float>(i), 240.0f);
    for (int k = 0; k < kKeyFrames; ++k) {
      feature::OrbFeatures f;
      for (const auto& p : pixels) f.keypoints.emplace_back(p, 31.0f, 0.0f, 0.0f, 0);
      f.descriptors = cv::Mat(static_cast<int>(pixels.size()), 32, CV_8U, cv::Scalar(k));
      Frame frame(static_cast<std::uint64_t>(10 * k), static_cast<double>(k), f, Camera());
      frame.T_cw = geometry::SE3();
      kfs.push_back(std::make_shared<KeyFrame>(map.newKeyFrameId(), frame));
      map.addKeyFrame(kfs.back());
    }
    for (int k = 0; k + 1 < kKeyFrames; ++k) {
      for (std::size_t i = 0; i < 20; ++i) {
        const auto& a = kfs[static_cast<std::size_t>(k)];
        const auto& b = kfs[static_cast<std::size_t>(k + 1)];
        auto p = std::make_shared<MapPoint>(map.newMapPointId(), Eigen::Vector3d(0, 0, 5), a);
        a->addMapPoint(p, 20 + i);  // a's second half, b's first half
        p->addObservation(a, 20 + i);
        b->addMapPoint(p, i);
        p->addObservation(b, i);
        map.addMapPoint(p);
      }
    }
    for (auto& kf : kfs) kf->updateConnections();
  }
};

// A fixed answer standing in for the ORB source; counts how often it was asked.
class FixedSource : public LoopCandidateSource {
 public:
  explicit FixedSource(std::vector<LoopCandidate> answer) : answer_(std::move(answer)) {}
  std::string name() const override { return "fixed"; }
  std::vector<LoopCandidate> candidates(const std::shared_ptr<KeyFrame>&) override {
    ++*queries_;
    return answer_;
  }
  void reset() override { ++*resets_; }
  std::shared_ptr<int> queries_ = std::make_shared<int>(0);
  std::shared_ptr<int> resets_ = std::make_shared<int>(0);

 private:
  std::vector<LoopCandidate> answer_;
};

HgiFrameResult Stored(double t) {
  HgiFrameResult r;
  r.timestamp = t;
  r.frame = static_cast<std::size_t>(std::lround(10 * t));
  r.stored = true;
  return r;
}

HgiFrameResult Accepted(double t, double match_t, double score) {
  HgiFrameResult r = Stored(t);
  r.accepted = true;
  r.match_timestamp = match_t;
  r.match_frame = static_cast<std::size_t>(std::lround(10 * match_t));
  r.score = score;
  return r;
}

std::vector<std::uint64_t> Ids(const std::vector<LoopCandidate>& candidates) {
  std::vector<std::uint64_t> ids;
  for (const auto& c : candidates) ids.push_back(c.keyframe->id);
  return ids;
}

TEST(HgiLoopSource, MapsAMatchToTheNearestKeyFrameInTimeSkippingCulledOnes) {
  ChainMap m;
  auto results = std::make_shared<HgiResults>();
  HgiLoopSource source(results, m.map, std::make_unique<FixedSource>(std::vector<LoopCandidate>{}));
  const KeyFrame& query = *m.kfs[9];
  EXPECT_EQ(source.nearestKeyFrame(3.4, query), m.kfs[3]);
  EXPECT_EQ(source.nearestKeyFrame(3.6, query), m.kfs[4]);
  m.kfs[3]->setBad(m.map);
  ASSERT_TRUE(m.kfs[3]->isBad());
  EXPECT_EQ(source.nearestKeyFrame(3.4, query), m.kfs[4]);  // 0.6 s away, kf 2 is 1.4 s away
  // Only keyframes older than the query, and none further than the largest gap (2 s).
  EXPECT_EQ(source.nearestKeyFrame(5.4, *m.kfs[5]), m.kfs[4]);
  EXPECT_EQ(source.nearestKeyFrame(12.5, query), nullptr);
}

TEST(HgiLoopSource, HandsOnTheMatchedKeyFrameAndItsNeighboursInsteadOfOrb) {
  ChainMap m;
  auto results = std::make_shared<HgiResults>();
  results->add(Stored(8.2));
  results->add(Accepted(8.5, 2.1, 0.9));  // matched frame nearest keyframe 2
  results->add(Accepted(9.0, 14.0, 0.7));  // no older keyframe within 2 s of 14 s
  results->add(Accepted(10.5, 5.0, 0.8));  // 1.5 s after the query: for a later keyframe
  auto orb = std::make_unique<FixedSource>(std::vector<LoopCandidate>{{nullptr, 1.0, "orb"}});
  const auto orb_queries = orb->queries_;
  HgiLoopSource source(results, m.map, std::move(orb));
  const auto query = m.kfs[9];
  const auto c = source.candidates(query);
  EXPECT_EQ(*orb_queries, 1);  // asked (its consistency needs every query), not used
  // Keyframe 2, then its covisible neighbours 1 and 3 (equal weights: either order); the
  // query's own neighbour 8 would be excluded.
  auto ids = Ids(c);
  ASSERT_EQ(ids.size(), 3u);
  EXPECT_EQ(ids[0], m.kfs[2]->id);
  std::sort(ids.begin() + 1, ids.end());
  EXPECT_EQ(ids[1], m.kfs[1]->id);
  EXPECT_EQ(ids[2], m.kfs[3]->id);
  for (const auto& candidate : c) {
    EXPECT_EQ(candidate.source, kHgiSourceName);
    EXPECT_DOUBLE_EQ(candidate.score, 0.9);
  }
  EXPECT_EQ(source.counts().hgi_queries, 1);
  EXPECT_EQ(source.counts().hgi_matches, 1);
  EXPECT_EQ(source.counts().unmapped_matches, 1);
  // The diagnostic log: where each match went.
  const auto& log = source.handOns();
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].query_keyframe, query->id);
  EXPECT_EQ(log[0].hgi_frame, 85u);
  EXPECT_EQ(log[0].match_frame, 21u);
  EXPECT_TRUE(log[0].mapped);
  EXPECT_EQ(log[0].mapped_keyframe, m.kfs[2]->id);
  EXPECT_EQ(log[0].mapped_frame, m.kfs[2]->frame_id);
  EXPECT_EQ(log[0].candidates, 3);
  EXPECT_EQ(log[1].hgi_frame, 90u);
  EXPECT_FALSE(log[1].mapped);
  EXPECT_EQ(log[1].candidates, 0);
  // A match is handed on once (the default, HGI.source.everyKeyFrame 0).
  EXPECT_TRUE(source.candidates(query).empty());
  EXPECT_EQ(source.handOns().size(), 2u);
}

TEST(HgiLoopSource, HandsAMatchToEveryKeyFrameInItsWindowWhenAsked) {
  ChainMap m;
  auto results = std::make_shared<HgiResults>();
  results->add(Stored(8.2));
  results->add(Accepted(8.5, 2.1, 0.9));
  HgiSourceSettings settings;
  settings.every_keyframe = true;
  HgiLoopSource source(results, m.map, std::make_unique<FixedSource>(std::vector<LoopCandidate>{}),
                       settings);
  // Keyframes 9 and 8 lie within 1 s of the HGI frame: both get keyframe 2 and its neighbours.
  for (const int q : {9, 8}) {
    auto ids = Ids(source.candidates(m.kfs[static_cast<std::size_t>(q)]));
    ASSERT_EQ(ids.size(), 3u) << "keyframe " << q;
    EXPECT_EQ(ids[0], m.kfs[2]->id);
  }
  EXPECT_TRUE(source.candidates(m.kfs[7]).empty());  // 1.5 s from the HGI frame
  EXPECT_EQ(source.counts().hgi_matches, 2);
  ASSERT_EQ(source.handOns().size(), 2u);
  EXPECT_EQ(source.handOns()[1].query_keyframe, m.kfs[8]->id);
}

TEST(HgiLoopSource, EveryKeyFrameIsASetting) {
  EXPECT_FALSE(
      HgiSlamSettings::FromSettings(io::Settings::FromString("%YAML:1.0\n")).source.every_keyframe);
  EXPECT_TRUE(HgiSlamSettings::FromSettings(
                  io::Settings::FromString("%YAML:1.0\nHGI.source.everyKeyFrame: 1\n"))
                  .source.every_keyframe);
}

TEST(HgiLoopThread, ItsOwnVerificationIsASetting) {
  EXPECT_TRUE(HgiSlamSettings::FromSettings(io::Settings::FromString("%YAML:1.0\n")).thread.verify);
  EXPECT_FALSE(
      HgiSlamSettings::FromSettings(io::Settings::FromString("%YAML:1.0\nHGI.thread.verify: 0\n"))
          .thread.verify);
}

TEST(HgiLoopThread, DetectorSettingsAreLoopDetectionsWithTheFileOverThem) {
  const auto empty = io::Settings::FromString("%YAML:1.0\n");
  HgiThreadSettings thread;
  // Verified (the default): loop detection's thresholds, verification and consistency.
  auto o = ThreadDetectorSettings(empty, thread);
  EXPECT_TRUE(o.verification().enabled);
  EXPECT_DOUBLE_EQ(o.hgi.fusion.threshold, loop::LoopSettings::kHgiThreshold);
  EXPECT_EQ(o.consistency().queries, loop::LoopSettings::kConsistencyQueries);
  EXPECT_EQ(o.consistency().max_misses, loop::LoopSettings::kConsistencyMaxMisses);
  // Unverified: the thresholds chosen without verification.
  thread.verify = false;
  o = ThreadDetectorSettings(empty, thread);
  EXPECT_FALSE(o.verification().enabled);
  EXPECT_DOUBLE_EQ(o.hgi.fusion.threshold, loop::LoopSettings::kUnverifiedHgiThreshold);
  EXPECT_DOUBLE_EQ(o.geometric.threshold, loop::LoopSettings::kUnverifiedSingleModelThreshold);
  // The file's Loop.* keys win over both.
  const auto file =
      io::Settings::FromString("%YAML:1.0\nLoop.consistency: 4\nLoop.hgi.threshold: 0.7\n");
  o = ThreadDetectorSettings(file, thread);
  EXPECT_EQ(o.consistency().queries, 4u);
  EXPECT_DOUBLE_EQ(o.hgi.fusion.threshold, 0.7);
  thread.verify = true;
  o = ThreadDetectorSettings(file, thread);
  EXPECT_TRUE(o.verification().enabled);
  EXPECT_EQ(o.consistency().queries, 4u);
  EXPECT_DOUBLE_EQ(o.hgi.fusion.threshold, 0.7);
  EXPECT_THROW(ThreadDetectorSettings(
                   io::Settings::FromString("%YAML:1.0\nLoop.verify.candidates: 0\n"), thread),
               InputError);
}

TEST(HgiLoopSource, AfterAMapResetDropsMatchesIntoTheOldMap) {
  // The source saw keyframes up to t = 4 s before the reset; a later match to a frame at
  // 2.1 s points into the old map (here still in the map, to show the horizon alone drops it),
  // one to 6.0 s into the new one.
  ChainMap m;
  auto results = std::make_shared<HgiResults>();
  results->add(Stored(8.2));
  results->add(Accepted(8.5, 2.1, 0.9));
  results->add(Accepted(8.6, 6.0, 0.7));
  auto orb = std::make_unique<FixedSource>(std::vector<LoopCandidate>{});
  const auto orb_resets = orb->resets_;
  HgiLoopSource source(results, m.map, std::move(orb));
  source.skipped(m.kfs[4]);
  source.reset();
  EXPECT_EQ(*orb_resets, 1);
  auto ids = Ids(source.candidates(m.kfs[9]));
  ASSERT_EQ(ids.size(), 3u);
  EXPECT_EQ(ids[0], m.kfs[6]->id);
  std::sort(ids.begin() + 1, ids.end());
  EXPECT_EQ(ids[1], m.kfs[5]->id);
  EXPECT_EQ(ids[2], m.kfs[7]->id);
}

TEST(HgiLoopSource, FallsBackToOrbWhenHgiStoredNothingNearTheKeyFrame) {
  ChainMap m;
  auto results = std::make_shared<HgiResults>();
  results->add(Stored(1.0));
  results->add(Accepted(6.0, 2.0, 0.9));  // 3 s before the query: outside the 1.5 s window
  HgiLoopSource source(results, m.map,
                       std::make_unique<FixedSource>(std::vector<LoopCandidate>{{m.kfs[4], 0.5, "orb"}}));
  const auto c = source.candidates(m.kfs[9]);
  ASSERT_EQ(Ids(c), (std::vector<std::uint64_t>{m.kfs[4]->id}));
  EXPECT_EQ(c[0].source, kOrbFallbackName);
  EXPECT_EQ(source.counts().fallback_queries, 1);
  EXPECT_EQ(source.counts().hgi_queries, 0);
  // Once HGI stores near the query, HGI answers (nothing accepted: no candidates).
  results->add(Stored(8.9));
  EXPECT_TRUE(source.candidates(m.kfs[9]).empty());
  EXPECT_EQ(source.counts().hgi_queries, 1);
}

// ---- end to end on a small rendered loop ----

using testing::HalfKitti;  // the small rendered loop shared with the other loop test
using testing::SmallLoop;

// The model-free HGI features: they need no model files, so the test runs the same anywhere.
feature::HgiFeatureSettings ModelFreeFeatures() {
  feature::HgiFeatureSettings s;
  s.geometric_backend = feature::GeometricBackend::kSift;
  s.saliency_backend = feature::SaliencyBackend::kSpectralResidual;
  return s;
}

feature::HgiFeatureExtractor MakeFeatures() {
  const auto s = ModelFreeFeatures();
  auto geometric = feature::CreateGeometricExtractor(s, {});
  auto saliency = feature::CreateSaliencyModel(s, {});
  return feature::HgiFeatureExtractor(s, std::move(geometric.backend), std::move(saliency.backend));
}

// ORB, SIFT and salient vocabularies (k 10, L 3) from another city (seed 1001) on the same shape.
loop::LoopVocabularies TestVocabularies() {
  static loop::LoopVocabularies v;
  if (v.orb) return v;
  sim::SimSettings settings;
  settings.seed = 1001;
  settings.threads = 1;
  const sim::Simulator other(sim::MakeShapeTrajectory(SmallLoop()), HalfKitti(), settings);
  auto context = other.makeContext();
  const feature::OrbExtractor orb;
  feature::HgiFeatureExtractor features = MakeFeatures();
  std::vector<cv::Mat> orb_d, sift_d, salient_d;
  for (std::size_t i = 0; i < other.frameCount(); i += 12) {
    const cv::Mat image = other.render(i, context.get());
    orb_d.push_back(orb.extract(image).descriptors);
    sift_d.push_back(features.geometric(i, image).filtered.descriptors);
    salient_d.push_back(features.salient(image).descriptors);
  }
  bow::TrainingSettings training;
  training.branching = 10;
  training.depth = 3;
  training.threads = 1;
  v.orb = std::make_shared<const bow::OrbVocabulary>(
      bow::TrainVocabulary<bow::BinaryDescriptor256>(orb_d, training));
  v.geometric = std::make_shared<const loop::GeometricVocabulary>(
      bow::TrainVocabulary<bow::FloatDescriptor128>(sift_d, training));
  v.salient = std::make_shared<const bow::SalientVocabulary>(
      bow::TrainVocabulary<bow::ByteDescriptor128>(salient_d, training));
  return v;
}

struct HgiRun {
  std::unique_ptr<sim::Simulator> sim;
  std::unique_ptr<System> system;
  double ate = -1, length = 0;
};

HgiRun RunWithHgi(std::size_t frames) {
  HgiRun r;
  sim::SimSettings settings;
  settings.seed = 1;
  settings.threads = 1;
  r.sim = std::make_unique<sim::Simulator>(sim::MakeShapeTrajectory(SmallLoop()), HalfKitti(), settings);
  const loop::LoopVocabularies vocabularies = TestVocabularies();
  BowPlaceSettings bow;
  bow.feature_levels_up = 1;  // as loop_closing_test.cc for the L 3 tree
  auto place = std::make_unique<BowPlaceRecognizer>(vocabularies.orb, bow);
  auto orb = std::make_unique<OrbLoopSource>(*place);
  // The thread's detector defaults, as the factory builds them from an empty settings file.
  loop::LoopSettings loop_settings =
      ThreadDetectorSettings(io::Settings::FromString("%YAML:1.0\n"), HgiThreadSettings{});
  // The defaults' storage threshold is a similarity of the full-size vocabularies; the test's
  // small ones score higher and would store almost nothing. The rendered car never stops, so
  // every HGI frame is stored (the stationary guard is loop_detectors_test.cc's business).
  loop_settings.setStorageThreshold(1.0);
  auto hgi = std::make_unique<HgiLoopThread>(
      std::make_unique<loop::LoopWordsExtractor>(MakeFeatures(), feature::OrbSettings{}, vocabularies,
                                                 loop_settings.verification().enabled, false,
                                                 loop::UsesOrbFeatures(
                                                     loop_settings.verification().features)),
      loop::CreateLoopDetector(loop::LoopMode::kHgi, loop_settings, vocabularies), HgiThreadSettings{});
  r.system = std::make_unique<System>(HalfKitti(), testing::FramesAsTheyAre(), SystemOptions{true}, std::move(place),
                                      std::move(orb), std::move(hgi));
  auto context = r.sim->makeContext();
  const auto& truth = r.sim->groundTruth().poses;
  for (std::size_t i = 0; i < std::min(frames, r.sim->frameCount()); ++i)
    r.system->track(r.sim->render(i, context.get()), truth[i].timestamp);
  r.system->shutdown();
  std::vector<Eigen::Vector3d> estimated, reference;
  for (const auto& p : r.system->frameTrajectory()) {
    if (p.lost) continue;
    estimated.push_back(p.T_wc.translation());
    reference.push_back(truth[p.frame_id].pose.translation());
  }
  if (estimated.size() > 2) {
    const geometry::Sim3 S = eval::Umeyama(estimated, reference, true);
    double sum = 0;
    for (std::size_t i = 0; i < estimated.size(); ++i) sum += (reference[i] - S * estimated[i]).squaredNorm();
    r.ate = std::sqrt(sum / static_cast<double>(estimated.size()));
    for (std::size_t i = 1; i < reference.size(); ++i) r.length += (reference[i] - reference[i - 1]).norm();
  }
  return r;
}

TEST(HgiLoopSource, ClosesARenderedLoopEndToEnd) {
  // One lap is about 230 frames; 260 come back past the start (as loop_closing_test.cc).
  const HgiRun r = RunWithHgi(260);
  const HgiThreadReport report = r.system->hgiThread()->report();
  const auto loops = r.system->loopClosing()->loops();
  const auto counts = r.system->hgiSource()->counts();
  std::printf("HGI: %zu triples, %zu stored, %zu accepted, %zu skipped; %.0f bytes per stored "
              "frame; source: %d HGI queries, %d fallback; %zu loops; ATE %.3f%%\n",
              report.triples, report.stored_frames, report.accepted, report.skipped_triples,
              report.bytesPerStoredFrame(), counts.hgi_queries, counts.fallback_queries, loops.size(),
              100 * r.ate / r.length);
  EXPECT_EQ(report.triples, 260u / 3);  // sequential: every triple, nothing skipped
  EXPECT_EQ(report.skipped_triples, 0u);
  EXPECT_GT(counts.hgi_queries, counts.fallback_queries);
  ASSERT_GE(loops.size(), 1u);
  const auto& truth = r.sim->groundTruth().poses;
  int from_hgi = 0;
  for (const auto& l : loops) {
    const double d =
        (truth[l.query_frame].pose.translation() - truth[l.matched_frame].pose.translation()).norm();
    std::printf("loop (%s): frame %llu with frame %llu, %.1f m apart, %d projected\n", l.source.c_str(),
                static_cast<unsigned long long>(l.query_frame),
                static_cast<unsigned long long>(l.matched_frame), d, l.projected_matches);
    EXPECT_LT(d, 10.0) << "a false loop";
    from_hgi += l.source == kHgiSourceName;
  }
  EXPECT_GE(from_hgi, 1) << "no loop came from the HGI source";
  // Without loop closing this run ends at 0.3% (loop_closing_test.cc).
  EXPECT_LT(r.ate, 0.002 * r.length);
}

}  // namespace
}  // namespace hgi::slam
