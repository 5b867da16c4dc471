#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "hgi/bow/training.h"
#include "hgi/eval/alignment.h"
#include "hgi/feature/orb_extractor.h"
#include "hgi/sim/shapes.h"
#include "hgi/sim/simulator.h"
#include "hgi/sim/source.h"
#include "hgi/slam/closing/common_region.h"
#include "hgi/slam/closing/loop_closing.h"
#include "hgi/slam/closing/loop_confirmation.h"
#include "hgi/slam/closing/orb_loop_source.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/place/bow_place_recognizer.h"
#include "hgi/slam/system.h"
#include "hgi/slam/testing/frames_as_they_are.h"
#include "hgi/slam/testing/small_loop.h"

namespace hgi::slam {
namespace {

using testing::HalfKitti;  // the small rendered loop shared with the other loop test
using testing::SmallLoop;

struct LoopRun {
  std::unique_ptr<sim::Simulator> sim;
  std::unique_ptr<System> system;
  double ate = -1, length = 0;
  std::size_t frames = 0;
};

// k 10, L 3 ORB vocabulary from another city (seed 1001) along the same shape.
std::shared_ptr<const bow::OrbVocabulary> TestVocabulary() {
  static std::shared_ptr<const bow::OrbVocabulary> vocabulary;
  if (vocabulary) return vocabulary;
  sim::SimSettings settings;
  settings.seed = 1001;
  settings.threads = 1;
  const sim::Simulator other(sim::MakeShapeTrajectory(SmallLoop()), HalfKitti(), settings);
  auto context = other.makeContext();
  const feature::OrbExtractor extractor;
  std::vector<cv::Mat> descriptors;
  for (std::size_t i = 0; i < other.frameCount(); i += 12)
    descriptors.push_back(extractor.extract(other.render(i, context.get())).descriptors);
  bow::TrainingSettings training;
  training.branching = 10;
  training.depth = 3;
  training.threads = 1;
  vocabulary = std::make_shared<const bow::OrbVocabulary>(
      bow::TrainVocabulary<bow::BinaryDescriptor256>(descriptors, training));
  return vocabulary;
}

BowPlaceSettings TestBowSettings() {
  BowPlaceSettings s;
  s.feature_levels_up = 1;  // features grouped at depth 2, as 4 levels up in an L 6 tree
  return s;
}

// What a test changes in loop closing: the BoW region and the temporal confirmation.
struct LoopVariant {
  std::size_t region = LoopClosingSettings{}.bow_candidate_covisibles;
  LoopConfirmationSettings confirmation;
};

LoopRun RunLoop(bool close_loops, std::size_t frames, bool sequential = true,
                const LoopVariant& variant = {}) {
  LoopRun r;
  sim::SimSettings settings;
  settings.seed = 1;
  settings.threads = 1;
  r.sim = std::make_unique<sim::Simulator>(sim::MakeShapeTrajectory(SmallLoop()), HalfKitti(),
                                           settings);
  auto place = std::make_unique<BowPlaceRecognizer>(TestVocabulary(), TestBowSettings());
  std::unique_ptr<LoopCandidateSource> source;
  if (close_loops) source = std::make_unique<OrbLoopSource>(*place);
  SlamSettings slam = testing::FramesAsTheyAre();
  slam.loop_closing.bow_candidate_covisibles = variant.region;
  slam.loop_closing.confirmation = variant.confirmation;
  r.system = std::make_unique<System>(HalfKitti(), slam, SystemOptions{sequential},
                                      std::move(place), std::move(source));
  auto context = r.sim->makeContext();
  r.frames = std::min(frames, r.sim->frameCount());
  const auto& truth = r.sim->groundTruth().poses;
  for (std::size_t i = 0; i < r.frames; ++i)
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
    for (std::size_t i = 0; i < estimated.size(); ++i)
      sum += (reference[i] - S * estimated[i]).squaredNorm();
    r.ate = std::sqrt(sum / static_cast<double>(estimated.size()));
    for (std::size_t i = 1; i < reference.size(); ++i)
      r.length += (reference[i] - reference[i - 1]).norm();
  }
  return r;
}

Eigen::Vector3d TruePosition(const LoopRun& r, const KeyFrame& kf) {
  return r.sim->groundTruth().poses[kf.frame_id].pose.translation();
}

// ORB-SLAM2's verification: the candidate alone, corrected where verified.
LoopVariant OrbSlam2Path() {
  LoopVariant v;
  v.region = 0;
  v.confirmation.keyframes = 0;
  return v;
}

// The defaults (ORB-SLAM3's region and confirmation) with `keyframes` confirming.
LoopVariant ConfirmedBy(int keyframes) {
  LoopVariant v;
  v.confirmation.keyframes = keyframes;
  return v;
}

// One lap is about 230 frames; 260 come back past the start and give the detector the three
// consistent keyframes it needs. One run serves every test below.
constexpr std::size_t kFrames = 260;

LoopRun& ClosedLoopRun() {
  static LoopRun run = RunLoop(true, kFrames, true, OrbSlam2Path());
  return run;
}

TEST(LoopClosing, ClosesARenderedLoopEndToEnd) {
  const LoopRun& r = ClosedLoopRun();
  const auto loops = r.system->loopClosing()->loops();
  std::printf("%zu frames, %zu loops; ATE with loop closing %.3f m = %.3f%% of %.0f m\n",
              r.frames, loops.size(), r.ate, 100 * r.ate / r.length, r.length);
  ASSERT_GE(loops.size(), 1u);
  const auto& truth = r.sim->groundTruth().poses;
  for (const auto& l : loops) {
    const double d = (truth[l.query_frame].pose.translation() -
                      truth[l.matched_frame].pose.translation())
                         .norm();
    std::printf("loop: frame %llu with frame %llu, %.1f m apart, %d inliers, %d projected, "
                "scale %.3f, %zu keyframes corrected from frame %llu on\n",
                static_cast<unsigned long long>(l.query_frame),
                static_cast<unsigned long long>(l.matched_frame), d, l.sim3_inliers,
                l.projected_matches, l.scale, l.corrected_keyframes,
                static_cast<unsigned long long>(l.oldest_corrected_frame));
    EXPECT_LT(d, 10.0) << "a false loop";
    EXPECT_GE(l.projected_matches, LoopClosingSettings{}.min_projected_matches);
  }
  // Every accepted loop passed the check in the query's covisible keyframes (ORB-SLAM3's).
  const CovisibleVerificationSettings covisible;
  int accepted = 0;
  for (const auto& c : r.system->loopClosing()->candidateRecords()) {
    if (c.outcome != "accepted") continue;
    ++accepted;
    std::printf("accepted candidate: frame %llu with frame %llu, %d of %zu covisible keyframes "
                "verify\n",
                static_cast<unsigned long long>(c.query_frame),
                static_cast<unsigned long long>(c.matched_frame), c.covisible_verified,
                c.covisible_matches.size());
    EXPECT_GE(c.covisible_verified, covisible.min_keyframes);
  }
  EXPECT_EQ(accepted, static_cast<int>(loops.size()));
  for (const auto& l : loops) {
    EXPECT_EQ(l.confirmations, 0);  // corrected where verified (ORB-SLAM2)
    EXPECT_EQ(l.detected_frame, l.query_frame);
  }
  EXPECT_TRUE(r.system->loopClosing()->confirmationRecords().empty());
  EXPECT_GE(r.system->loopClosing()->globalBAsFinished(), 1);
  // Without loop closing this run ends at 0.3% (measured: 0.32% over 320 frames).
  EXPECT_LT(r.ate, 0.002 * r.length);
}

TEST(LoopClosing, ConfirmsTheLoopFromTheNextKeyFrameBeforeCorrectingIt) {
  // The defaults (ORB-SLAM3's region, LoopClosing.confirmKeyFrames 1): verified at one keyframe,
  // found again from the next (ORB-SLAM3's thresholds), corrected there with the verified
  // similarity carried to it.
  const LoopRun r = RunLoop(true, kFrames, true);
  const auto loops = r.system->loopClosing()->loops();
  const auto confirmations = r.system->loopClosing()->confirmationRecords();
  std::printf("with confirmation: %zu loops, %zu confirmation tries; ATE %.3f%%\n", loops.size(),
              confirmations.size(), 100 * r.ate / r.length);
  ASSERT_GE(loops.size(), 1u);
  const auto& truth = r.sim->groundTruth().poses;
  for (const auto& l : loops) {
    EXPECT_LT((truth[l.query_frame].pose.translation() - truth[l.matched_frame].pose.translation())
                  .norm(),
              10.0);
    EXPECT_EQ(l.confirmations, 1);
    EXPECT_LT(l.detected_frame, l.query_frame);
    EXPECT_GE(l.projected_matches, LoopClosingSettings{}.min_projected_matches);
    const auto corrected = std::find_if(
        confirmations.begin(), confirmations.end(),
        [&](const auto& c) { return c.frame == l.query_frame && c.outcome == "corrected"; });
    ASSERT_NE(corrected, confirmations.end());
    std::printf(
        "loop %llu -> %llu verified at frame %llu: %d projected, %d optimised, %d "
        "reprojected\n",
        static_cast<unsigned long long>(l.query_frame),
        static_cast<unsigned long long>(l.matched_frame),
        static_cast<unsigned long long>(l.detected_frame), corrected->projected,
        corrected->optimised, corrected->reprojected);
    EXPECT_EQ(corrected->detected_frame, l.detected_frame);
    EXPECT_GE(corrected->reprojected, LoopClosingSettings{}.confirmation.min_reprojected);
  }
  EXPECT_LT(r.ate, 0.002 * r.length);
}

TEST(LoopClosing, ConfirmsOverTwoKeyFramesWhenAsked) {
  // LoopClosing.confirmKeyFrames 2: one keyframe confirms (the similarity carried on), the
  // second corrects.
  const LoopRun r = RunLoop(true, kFrames, true, ConfirmedBy(2));
  const auto loops = r.system->loopClosing()->loops();
  const auto confirmations = r.system->loopClosing()->confirmationRecords();
  std::printf("confirmed by two: %zu loops, %zu confirmation tries; ATE %.3f%%\n", loops.size(),
              confirmations.size(), 100 * r.ate / r.length);
  ASSERT_GE(loops.size(), 1u);
  for (const auto& l : loops) {
    EXPECT_EQ(l.confirmations, 2);
    int confirmed = 0, corrected = 0;
    for (const auto& c : confirmations) {
      if (c.detected_frame != l.detected_frame) continue;
      confirmed += c.outcome == "confirmed";
      corrected += c.outcome == "corrected";
      if (c.outcome == "corrected") {
        EXPECT_EQ(c.frame, l.query_frame);
      } else if (c.outcome == "confirmed") {
        EXPECT_LT(c.frame, l.query_frame);
      }
    }
    EXPECT_EQ(confirmed, 1);
    EXPECT_EQ(corrected, 1);
  }
  EXPECT_LT(r.ate, 0.002 * r.length);
}

TEST(LoopClosing, ForgetsOrReplacesAVerifiedLoopTheNextKeyFramesDoNotFindAgain) {
  // Confirmation that no keyframe can pass (more reprojected matches than a keyframe has
  // points): every verified loop waits and is never corrected. Along the revisit each next
  // keyframe misses it and then verifies a loop of its own, which replaces the waiting one
  // (ORB-SLAM3's DetectCommonRegionsFromBoW after a miss); with one miss allowed, the miss drops
  // it first (mnLoopNumNotFound).
  for (const int max_misses : {2, 1}) {
    LoopVariant impossible = ConfirmedBy(1);
    impossible.confirmation.min_reprojected = 1000000;
    impossible.confirmation.max_misses = max_misses;
    const LoopRun r = RunLoop(true, kFrames, true, impossible);
    const auto closing = r.system->loopClosing();
    const auto confirmations = closing->confirmationRecords();
    const LoopVerificationCounts counts = closing->counts();
    std::printf(
        "unconfirmable, %d miss(es) allowed: %d verified, %d replaced, %d forgotten, %zu "
        "tries; ATE %.3f%%\n",
        max_misses, counts.pending, counts.replaced, counts.unconfirmed, confirmations.size(),
        100 * r.ate / r.length);
    EXPECT_TRUE(closing->loops().empty());
    ASSERT_GE(counts.pending, 2);  // the rendered loop is verified along the revisit
    // Each verified loop ends replaced or dropped, but for one still waiting when the run ends.
    EXPECT_LE(counts.unconfirmed + counts.replaced, counts.pending);
    EXPECT_GE(counts.unconfirmed + counts.replaced + 1, counts.pending);
    std::map<std::uint64_t, std::vector<std::string>> tries;  // per verifying frame
    for (const auto& c : confirmations) tries[c.detected_frame].push_back(c.outcome);
    int dropped = 0;
    for (const auto& [frame, outcomes] : tries) {
      ASSERT_FALSE(outcomes.empty());
      EXPECT_LE(static_cast<int>(outcomes.size()), max_misses) << "frame " << frame;
      for (std::size_t i = 0; i + 1 < outcomes.size(); ++i) EXPECT_EQ(outcomes[i], "missed");
      dropped += outcomes.back() == "dropped";
      if (outcomes.back() == "dropped") {
        EXPECT_EQ(static_cast<int>(outcomes.size()), max_misses) << "frame " << frame;
      }
    }
    EXPECT_EQ(dropped, counts.unconfirmed);
    if (max_misses == 1) {
      EXPECT_GE(counts.unconfirmed, 1);
      EXPECT_EQ(counts.replaced, 0);  // dropped before the keyframe verifies its own
    } else {
      EXPECT_GE(counts.replaced, 1);
    }
    // Without a correction the drift stays (0.32% without loop closing, 0.07% with).
    EXPECT_GT(r.ate, 0.002 * r.length);
  }
}

TEST(LoopClosing, ClosesTheLoopInItsOwnThread) {
  // Local mapping, loop closing and the global BA in their own threads (under ThreadSanitizer
  // with scripts/tsan.sh); timing decides when the loop is found, so only the outcome is fixed.
  const LoopRun r = RunLoop(true, kFrames, false);
  const auto loops = r.system->loopClosing()->loops();
  std::printf("threaded: %zu loops, %d global BA finished, %d interrupted; ATE %.3f%%\n",
              loops.size(), r.system->loopClosing()->globalBAsFinished(),
              r.system->loopClosing()->globalBAsInterrupted(), 100 * r.ate / r.length);
  ASSERT_GE(loops.size(), 1u);
  const auto& truth = r.sim->groundTruth().poses;
  for (const auto& l : loops)
    EXPECT_LT((truth[l.query_frame].pose.translation() - truth[l.matched_frame].pose.translation())
                  .norm(),
              10.0);
  EXPECT_LT(r.ate, 0.005 * r.length);
}

// The closed run's first loop: its two keyframes, the map's good keyframes and a place
// recogniser holding them (query and matched are null when the run closed no loop).
struct FirstLoop {
  std::shared_ptr<KeyFrame> query, matched;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  std::unique_ptr<BowPlaceRecognizer> place;
};

FirstLoop FirstLoopOf(LoopRun& r) {
  FirstLoop out;
  const auto loops = r.system->loopClosing()->loops();
  for (const auto& kf : r.system->map().keyFrames()) {
    if (kf->isBad()) continue;
    out.keyframes.push_back(kf);
    if (loops.empty()) continue;
    if (kf->id == loops.front().query_keyframe) out.query = kf;
    if (kf->id == loops.front().matched_keyframe) out.matched = kf;
  }
  out.place = std::make_unique<BowPlaceRecognizer>(TestVocabulary(), TestBowSettings());
  for (const auto& kf : out.keyframes) out.place->add(kf);
  return out;
}

// ORB-SLAM3's bag-of-words region (the candidate's covisible keyframes in the BoW matching,
// 15 RANSAC inliers, the guided projection) over the closed run's map: the loop's own pair is
// now one covisible neighbourhood, which the region check drops (ORB-SLAM3's bAbortByNearKF),
// and the most similar keyframe from another place is still rejected. (ASSERTs return from
// here only; the caller's checks are done by then.)
void CheckBowRegionVerification(LoopRun& r) {
  FirstLoop loop = FirstLoopOf(r);
  ASSERT_TRUE(loop.query && loop.matched);
  const auto& query = loop.query;
  const auto& matched = loop.matched;
  const auto& keyframes = loop.keyframes;
  BowPlaceRecognizer* place = loop.place.get();
  LoopClosingSettings settings;
  settings.bow_candidate_covisibles = 10;  // ORB-SLAM3's nNumCovisibles
  LoopClosing closing(settings, MatcherSettings{}, BundleAdjustmentSettings{}, r.system->map(),
                      *place, r.system->localMapping(), std::make_unique<OrbLoopSource>(*place));
  EXPECT_FALSE(closing.verify(query, {{matched, 1.0}}).accepted);
  auto records = closing.candidateRecords();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].outcome, "near_query");
  EXPECT_GE(records[0].bow_matches_covisibles, records[0].bow_matches);
  // The record keeps the map points both keyframes hold (nothing changed the map since).
  EXPECT_EQ(records[0].query_points, query->trackedMapPoints(1));
  EXPECT_EQ(records[0].matched_points, matched->trackedMapPoints(1));
  EXPECT_GE(records[0].matched_points, records[0].bow_matches);
  // A different place: the most similar keyframe more than 30 m from a first-lap query.
  const auto other_query = keyframes[keyframes.size() / 3];
  std::shared_ptr<KeyFrame> candidate;
  double best_score = -1;
  for (const auto& kf : keyframes) {
    const double d = (TruePosition(r, *kf) - TruePosition(r, *other_query)).norm();
    const double s = place->score(*other_query, *kf);
    if (d > 30.0 && s > best_score) best_score = s, candidate = kf;
  }
  ASSERT_TRUE(candidate);
  EXPECT_FALSE(closing.verify(other_query, {{candidate, best_score}}).accepted);
  records = closing.candidateRecords();
  ASSERT_EQ(records.size(), 2u);
  std::printf("another place: %d BoW matches alone, %d with the region, %d guided: %s\n",
              records[1].bow_matches, records[1].bow_matches_covisibles,
              records[1].guided_matches, records[1].outcome.c_str());
  EXPECT_GE(records[1].bow_matches_covisibles, records[1].bow_matches);
}

// Verification's projected count under low texture, on the closed run's loop (ORB-SLAM2's
// candidate alone, so the pair is not dropped as one neighbourhood): asked for one projected
// match more than the loop has, it fails on that count; when the count may also pass as a
// fraction of the query's map points that the loop reaches, it gets past it.
void CheckLowTextureVerification(LoopRun& r) {
  FirstLoop loop = FirstLoopOf(r);
  ASSERT_TRUE(loop.query && loop.matched);
  const auto& query = loop.query;
  const auto& matched = loop.matched;
  BowPlaceRecognizer* place = loop.place.get();
  const auto verify_with = [&](const LoopClosingSettings& settings) {
    LoopClosing closing(settings, MatcherSettings{}, BundleAdjustmentSettings{}, r.system->map(),
                        *place, r.system->localMapping(), std::make_unique<OrbLoopSource>(*place));
    closing.verify(query, {{matched, 1.0}});
    const auto records = closing.candidateRecords();
    return records.empty() ? LoopCandidateRecord{} : records.front();
  };
  LoopClosingSettings settings;
  settings.bow_candidate_covisibles = 0;
  settings.low_texture.projected_fraction = 0;  // the absolute count first
  const LoopCandidateRecord plain = verify_with(settings);
  ASSERT_GT(plain.projected_matches, 0) << plain.outcome;
  std::printf("low texture: %d projected of the query's %d map points: %s\n",
              plain.projected_matches, plain.query_points, plain.outcome.c_str());
  settings.min_projected_matches = plain.projected_matches + 1;
  EXPECT_EQ(verify_with(settings).outcome, "few_projected");
  settings.low_texture.projected_fraction = (plain.projected_matches - 0.5) / plain.query_points;
  settings.low_texture.min_scale = 0.5;
  const LoopCandidateRecord scaled = verify_with(settings);
  EXPECT_EQ(scaled.projected_matches, plain.projected_matches);
  EXPECT_NE(scaled.outcome, "few_projected");
  EXPECT_EQ(scaled.outcome, plain.outcome);
}

// ORB-SLAM3's temporal confirmation on the closed run's map (after the correction, so only the
// function's arithmetic and thresholds are checked): the keyframe before the loop's query finds
// the loop's points again through its pose relative to the query; placed at a
// keyframe of another place (the most similar one more than 30 m away, a look-alike), the
// keyframe after a first-lap query does not find that place's points.
void CheckTemporalConfirmation(LoopRun& r) {
  const auto loops = r.system->loopClosing()->loops();
  ASSERT_GE(loops.size(), 1u);
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  for (const auto& kf : r.system->map().keyFrames())
    if (!kf->isBad()) keyframes.push_back(kf);
  const auto at = [&](std::uint64_t id) {
    const auto it = std::find_if(keyframes.begin(), keyframes.end(),
                                 [&](const auto& kf) { return kf->id == id; });
    return it == keyframes.end() ? nullptr : *it;
  };
  const auto loop_points = [](const std::shared_ptr<KeyFrame>& kf) {
    std::vector<std::shared_ptr<MapPoint>> points;
    std::set<std::uint64_t> seen;
    auto region = kf->covisibles();
    region.push_back(kf);
    for (const auto& k : region)
      for (const auto& p : k->mapPoints())
        if (p && !p->isBad() && seen.insert(p->id).second) points.push_back(p);
    return points;
  };
  const LoopConfirmationSettings settings;
  LowTextureSettings absolute;  // the counts as ORB-SLAM3 has them
  absolute.optimised_fraction = absolute.reprojected_fraction = 0;
  const auto query = at(loops.front().query_keyframe);
  const auto matched = at(loops.front().matched_keyframe);
  ASSERT_TRUE(query && matched);
  // The query's neighbour in time, after the correction still placed relative to it.
  std::shared_ptr<KeyFrame> next;
  for (const auto& kf : keyframes)
    if (kf->id < query->id && (!next || kf->id > next->id)) next = kf;
  ASSERT_TRUE(next);
  const LoopConfirmation same =
      ConfirmLoop(*next, *query, geometry::Sim3(query->pose()), *matched, loop_points(matched),
                  settings, absolute, Sim3OptimizationSettings{}, MatcherSettings{});
  std::printf(
      "the loop from the keyframe before its query: %d projected, %d optimised, %d "
      "reprojected\n",
      same.projected, same.optimised, same.reprojected);
  EXPECT_TRUE(same.confirmed);
  EXPECT_GE(same.reprojected, settings.min_reprojected);
  EXPECT_EQ(CountMatches(same.matches), same.reprojected);
  EXPECT_EQ(same.keyframe_points, next->trackedMapPoints(1));
  EXPECT_EQ(same.min_optimised, settings.min_optimised);

  // Low texture: asked for one optimised inlier more than it has, the keyframe misses; when the
  // count may also pass as a fraction of its map points that it reaches, it confirms.
  LoopConfirmationSettings strict = settings;
  strict.min_optimised = same.optimised + 1;
  const auto confirm_with = [&](const LowTextureSettings& low_texture) {
    return ConfirmLoop(*next, *query, geometry::Sim3(query->pose()), *matched, loop_points(matched),
                       strict, low_texture, Sim3OptimizationSettings{}, MatcherSettings{});
  };
  const LoopConfirmation missed = confirm_with(absolute);
  EXPECT_FALSE(missed.confirmed);
  EXPECT_EQ(missed.optimised, same.optimised);
  EXPECT_EQ(missed.reprojected, -1);
  LowTextureSettings low_texture = absolute;
  low_texture.optimised_fraction = (same.optimised - 0.5) / same.keyframe_points;
  low_texture.min_scale = 0.5;
  const LoopConfirmation scaled = confirm_with(low_texture);
  EXPECT_EQ(scaled.min_optimised, same.optimised);
  EXPECT_TRUE(scaled.confirmed);
  EXPECT_EQ(scaled.reprojected, same.reprojected);
  // Never below min_scale of the absolute count, however few the points.
  low_texture.optimised_fraction = 1e-6;
  EXPECT_EQ(confirm_with(low_texture).min_optimised,
            static_cast<int>(std::ceil(0.5 * strict.min_optimised)));

  const auto first_lap = keyframes[keyframes.size() / 3];
  const auto after = keyframes[keyframes.size() / 3 + 1];
  std::shared_ptr<KeyFrame> look_alike;
  double best_score = -1;
  auto place = std::make_unique<BowPlaceRecognizer>(TestVocabulary(), TestBowSettings());
  for (const auto& kf : keyframes) place->add(kf);
  for (const auto& kf : keyframes) {
    const double d = (TruePosition(r, *kf) - TruePosition(r, *first_lap)).norm();
    const double s = place->score(*first_lap, *kf);
    if (d > 30.0 && s > best_score) best_score = s, look_alike = kf;
  }
  ASSERT_TRUE(look_alike);
  // As if the first-lap query had been verified against the look-alike where it stands.
  const LoopConfirmation other = ConfirmLoop(
      *after, *first_lap, geometry::Sim3(look_alike->pose()), *look_alike, loop_points(look_alike),
      settings, LowTextureSettings{}, Sim3OptimizationSettings{}, MatcherSettings{});
  std::printf("a look-alike from the next keyframe: %d projected, %d optimised, %d reprojected\n",
              other.projected, other.optimised, other.reprojected);
  EXPECT_FALSE(other.confirmed);
  EXPECT_LT(other.projected, settings.min_projected);
}

TEST(LoopClosing, VerificationRejectsACandidateFromAnotherPlace) {
  LoopRun& r = ClosedLoopRun();
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  for (const auto& kf : r.system->map().keyFrames())
    if (!kf->isBad()) keyframes.push_back(kf);
  ASSERT_GT(keyframes.size(), 10u);
  // Verification alone, through a loop closer over the same map.
  auto place = std::make_unique<BowPlaceRecognizer>(TestVocabulary(), TestBowSettings());
  for (const auto& kf : keyframes) place->add(kf);
  // The query: a keyframe of the first lap's second side; the candidate: the keyframe most
  // similar to it by bag of words among those more than 30 m away (a different place).
  const auto query = keyframes[keyframes.size() / 3];
  std::shared_ptr<KeyFrame> candidate;
  double best_score = -1, distance = 0;
  for (const auto& kf : keyframes) {
    const double d = (TruePosition(r, *kf) - TruePosition(r, *query)).norm();
    const double s = place->score(*query, *kf);
    if (d > 30.0 && s > best_score) best_score = s, candidate = kf, distance = d;
  }
  ASSERT_TRUE(candidate);
  // ORB-SLAM2's verification (the candidate alone); CheckBowRegionVerification below does the
  // same with the region, the default.
  LoopClosingSettings orb_slam2;
  orb_slam2.bow_candidate_covisibles = 0;
  LoopClosing closing(orb_slam2, MatcherSettings{}, BundleAdjustmentSettings{}, r.system->map(),
                      *place, r.system->localMapping(), std::make_unique<OrbLoopSource>(*place));
  const LoopVerification v = closing.verify(query, {{candidate, best_score}});
  const auto c = closing.counts();
  std::printf("query frame %llu, candidate frame %llu %.0f m away, BoW score %.3f: %s (few BoW "
              "matches %d, RANSAC failed %d, few inliers %d, few projected %d)\n",
              static_cast<unsigned long long>(query->frame_id),
              static_cast<unsigned long long>(candidate->frame_id), distance, best_score,
              v.accepted ? "accepted" : "rejected", c.few_bow_matches, c.ransac_failed,
              c.few_inliers, c.few_projected);
  EXPECT_FALSE(v.accepted);
  // The same run's map serves the region's and the confirmation's checks (one rendered run
  // per test process).
  CheckBowRegionVerification(r);
  CheckTemporalConfirmation(r);
  CheckLowTextureVerification(r);
}

}  // namespace
}  // namespace hgi::slam
