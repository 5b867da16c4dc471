// The detectors on hand-made bags of words: each "place" has its own 50 words (weight 1/50,
// L1-normalised), so L1 scores are known exactly: 1 for the same place, 0 for another, 0.5
// when half of the words are shared.

#include <gtest/gtest.h>

#include <cmath>

#include "hgi/loop/bow_loop_detector.h"
#include "hgi/loop/hgi_loop_detector.h"
#include "hgi/loop/orb_loop_detector.h"

namespace hgi::loop {
namespace {

constexpr int kWordsPerPlace = 50;

// Words of place `p`, the first `shared` of them replaced by words of no other place.
bow::BowVector PlaceWords(int p, int replaced = 0) {
  std::vector<bow::WordWeight> items;
  for (int i = 0; i < kWordsPerPlace; ++i) {
    const int word = i < replaced ? 100000 + p * kWordsPerPlace + i : p * kWordsPerPlace + i;
    items.push_back({static_cast<bow::WordId>(word), 1.0 / kWordsPerPlace});
  }
  return bow::BowVector::FromUnsorted(std::move(items), false);
}

LoopWords Words(std::size_t frame, int place, int geometric_replaced = 0, int salient_replaced = 0) {
  LoopWords w;
  w.frame = frame;
  w.orb = PlaceWords(place);
  w.geometric = PlaceWords(place, geometric_replaced);
  w.salient = PlaceWords(place, salient_replaced);
  return w;
}

double F(double x) { return x <= 0 ? 1.0 : 1.0 - std::exp(-1.0 / x); }

TEST(HgiLoopDetector, RevisitIsAcceptedWithTheHandComputedFusedScore) {
  HgiLoopDetector detector(bow::Scoring::kL1, bow::Scoring::kL1);  // raw L1 scores (s_hat 1)
  std::size_t frame = 1;
  for (int p = 0; p < 20; ++p, frame += 3) {
    const LoopQuery q = detector.process(Words(frame, p));
    EXPECT_FALSE(q.accepted) << "new place " << p;
    EXPECT_TRUE(q.stored);
  }
  // Place 3 again, every word the same: d_g = d_s = 0, s = 1.
  LoopQuery q = detector.process(Words(frame, 3));
  frame += 3;
  EXPECT_TRUE(q.accepted);
  EXPECT_EQ(q.match, 1 + 3 * 3);
  EXPECT_DOUBLE_EQ(q.score, 1.0);
  // Place 5 with half of the geometric words changed: s_g = 0.5, d_g = 0.5, d_s = 0:
  // s = F(0.5) F(0.7 * 0.5) = 0.864665 * 0.942568 = 0.815005, under s_th 0.82: no loop.
  q = detector.process(Words(frame, 5, 25, 0));
  frame += 3;
  EXPECT_EQ(q.match, 1 + 5 * 3);
  EXPECT_NEAR(q.geometric_score, 0.5, 1e-12);
  EXPECT_NEAR(q.salient_score, 1.0, 1e-12);
  EXPECT_NEAR(q.geometric_distance, 0.5, 1e-12);
  EXPECT_NEAR(q.score, F(0.5) * F(0.35), 1e-12);
  EXPECT_NEAR(q.score, 0.815005, 1e-6);
  EXPECT_TRUE(q.eligible);
  EXPECT_FALSE(q.accepted);
  // Salient words changed instead: d_s = 0.5, d_g = 0: s = F(0.5) F(0.15) = 0.8634 > 0.82.
  q = detector.process(Words(frame, 7, 0, 25));
  EXPECT_NEAR(q.score, F(0.5) * F(0.15), 1e-12);
  EXPECT_TRUE(q.accepted);
  EXPECT_EQ(q.match, 1 + 7 * 3);
}

TEST(HgiLoopDetector, TemporalWindowAndStoppedCameraGiveNoLoop) {
  HgiLoopSettings settings;
  settings.gating.temporal_window = 10;
  HgiLoopDetector detector(bow::Scoring::kL1, bow::Scoring::kL1, settings);
  std::size_t frame = 1;
  for (int p = 0; p < 12; ++p, frame += 3) detector.process(Words(frame, p));
  // The camera stops at place 11 for 30 HGI frames: nothing new is stored (s = 1 to the last
  // stored frame, above the storage threshold), so place 11 stays inside the window.
  for (int i = 0; i < 30; ++i, frame += 3) {
    const LoopQuery q = detector.process(Words(frame, 11));
    EXPECT_FALSE(q.stored);
    EXPECT_FALSE(q.accepted) << "stopped for " << i + 1 << " HGI frames";
    EXPECT_NE(q.match, 1 + 11 * 3);
  }
  EXPECT_EQ(detector.size(), 12u);
  // Place 7 was stored 5 entries ago, inside the window: not a candidate.
  const LoopQuery recent = detector.process(Words(frame, 7));
  EXPECT_EQ(recent.match, -1);
  // Place 1 was stored 12 entries ago, outside it.
  const LoopQuery old = detector.process(Words(frame + 3, 1));
  EXPECT_TRUE(old.accepted);
  EXPECT_EQ(old.match, 1 + 1 * 3);
}

TEST(HgiLoopDetector, AlreadyClosedFrameIsNotReportedAgain) {
  HgiLoopDetector detector(bow::Scoring::kL1, bow::Scoring::kL1);
  std::size_t frame = 1;
  for (int p = 0; p < 20; ++p, frame += 3) detector.process(Words(frame, p));
  const LoopQuery first = detector.process(Words(frame, 2));
  ASSERT_TRUE(first.accepted);
  EXPECT_EQ(first.match, 1 + 2 * 3);
  // Place 2 again, slightly changed so that it is stored: its stored twin was closed.
  const LoopQuery second = detector.process(Words(frame + 3, 2, 5, 5));
  EXPECT_NE(second.match, 1 + 2 * 3);
  EXPECT_FALSE(second.accepted && second.match == 1 + 2 * 3);
}

TEST(HgiLoopDetector, StoragePolicyFollowsTheStorageThreshold) {
  HgiLoopSettings settings;
  // Half of both sets changed: d_g = d_s = 0.5, s = F(0) F(0.5) = 0.8647.
  settings.gating.storage_threshold = 0.86;
  HgiLoopDetector strict(bow::Scoring::kL1, bow::Scoring::kL1, settings);
  settings.gating.storage_threshold = 0.87;
  HgiLoopDetector loose(bow::Scoring::kL1, bow::Scoring::kL1, settings);
  EXPECT_TRUE(strict.process(Words(1, 0)).stored);
  EXPECT_TRUE(loose.process(Words(1, 0)).stored);
  LoopWords similar = Words(4, 0);
  similar.geometric = PlaceWords(0, 25);
  similar.salient = PlaceWords(0, 25);
  EXPECT_FALSE(strict.process(similar).stored);  // 0.8647 >= 0.86: too similar to store
  EXPECT_TRUE(loose.process(similar).stored);    // 0.8647 < 0.87
  EXPECT_EQ(strict.size(), 1u);
  EXPECT_EQ(loose.size(), 2u);
}

TEST(BowLoopDetector, ScoresWithTheOneModelFormula) {
  BowLoopDetector detector(LoopMode::kGeometric, bow::Scoring::kL1);
  std::size_t frame = 1;
  for (int p = 0; p < 20; ++p, frame += 3) detector.process(Words(frame, p));
  // The salient words do not matter to the geometric-only detector.
  LoopQuery q = detector.process(Words(frame, 4, 25, 50));
  EXPECT_EQ(q.match, 1 + 4 * 3);
  EXPECT_NEAR(q.geometric_score, 0.5, 1e-12);
  EXPECT_NEAR(q.score, F(0.5), 1e-12);  // 0.8647 > 0.82
  EXPECT_TRUE(q.accepted);
  EXPECT_EQ(q.salient_score, -1);
  BowLoopDetector salient(LoopMode::kSalient, bow::Scoring::kL1);
  frame = 1;
  for (int p = 0; p < 20; ++p, frame += 3) salient.process(Words(frame, p));
  q = salient.process(Words(frame, 4, 0, 30));  // s = 0.4, d = 0.6, F(0.6) = 0.811 < 0.82
  EXPECT_NEAR(q.score, F(0.6), 1e-12);
  EXPECT_FALSE(q.accepted);
  EXPECT_THROW(BowLoopDetector(LoopMode::kHgi, bow::Scoring::kL1), std::invalid_argument);
}

TEST(OrbLoopDetector, NeedsConsistentCandidatesInARow) {
  OrbLoopSettings settings;
  settings.consistency = 3;  // ORB-SLAM2
  settings.storage_threshold = 0.99;
  OrbLoopDetector detector(bow::Scoring::kL1, settings);
  std::size_t frame = 1;
  for (int p = 0; p < 30; ++p, frame += 3) detector.process(Words(frame, p));
  // Revisiting places 5, 6, 7, 8: each candidate group overlaps the previous query's, so the
  // consistency grows 0, 1, 2, 3 and only the fourth query is a loop.
  for (int p = 5; p <= 8; ++p, frame += 3) {
    const LoopQuery q = detector.process(Words(frame, p));
    EXPECT_EQ(q.match, 1 + p * 3) << p;
    EXPECT_NEAR(q.score, 1.0, 1e-12);
    EXPECT_EQ(q.accepted, p == 8) << p;
  }
  // A candidate unrelated to the previous one starts over.
  const LoopQuery jump = detector.process(Words(frame, 20));
  EXPECT_EQ(jump.match, 1 + 20 * 3);
  EXPECT_FALSE(jump.accepted);
}

TEST(OrbLoopDetector, CandidatesWeakerThanTheTemporalNeighboursAreDropped) {
  for (const bool min_score : {true, false}) {
    OrbLoopSettings settings;
    settings.consistency = 0;
    settings.storage_threshold = 1.01;  // store every frame
    settings.gating.temporal_window = 11;
    settings.use_min_neighbour_score = min_score;
    OrbLoopDetector detector(bow::Scoring::kL1, settings);
    std::size_t frame = 1;
    for (int p = 0; p < 30; ++p, frame += 3) detector.process(Words(frame, p));
    // Ten frames of place 50, each with its first k words replaced (k = 0..9): the query's
    // temporal neighbours.
    for (int k = 0; k < 10; ++k, frame += 3) {
      LoopWords w;
      w.frame = frame;
      w.orb = PlaceWords(50, k);
      detector.process(w);
    }
    // The query: words 10-49 of place 50 and 10 words of place 2. It scores 0.8 against each
    // neighbour and 0.2 against place 2: ORB-SLAM2's minScore (0.8) drops place 2.
    std::vector<bow::WordWeight> items;
    for (int i = 10; i < 50; ++i) items.push_back({static_cast<bow::WordId>(50 * 50 + i), 1.0 / 50});
    for (int i = 0; i < 10; ++i) items.push_back({static_cast<bow::WordId>(2 * 50 + i), 1.0 / 50});
    LoopWords q;
    q.frame = frame;
    q.orb = bow::BowVector::FromUnsorted(std::move(items), false);
    const LoopQuery r = detector.process(q);
    if (min_score) {
      EXPECT_EQ(r.match, -1);
    } else {
      EXPECT_EQ(r.match, 1 + 2 * 3);
      EXPECT_NEAR(r.score, 0.2, 1e-12);
    }
  }
}

}  // namespace
}  // namespace hgi::loop
