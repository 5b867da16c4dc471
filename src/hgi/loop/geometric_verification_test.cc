// Geometric verification on rendered frames with the model-free SIFT features: a block driven
// twice, so a frame of the second lap sees the place of the first lap again (a true revisit),
// and a frame half a lap away sees other facades drawn from the same texture bank (the
// repeated-facade confusion the verification is there to reject).

#include "hgi/loop/geometric_verification.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "hgi/feature/orb_extractor.h"
#include "hgi/feature/superpoint.h"
#include "hgi/loop/hgi_loop_detector.h"
#include "hgi/sim/shapes.h"
#include "hgi/sim/simulator.h"
#include "hgi/sim/source.h"
#include "hgi/util/error.h"

namespace hgi::loop {
namespace {

// SIFT keypoints per frame, as the loop detection's model-free fallback keeps.
constexpr int kSiftKeypoints = 1000;

class RenderedPairs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::ShapeSettings shape;
    shape.laps = 2;
    shape.block_length = 90;
    shape.block_width = 60;
    sim::SimSettings settings;
    settings.textures.facade_max_size = 256;  // fast rendering, as the simulator tests
    const sim::Simulator simulator(sim::MakeShapeTrajectory(shape),
                                   sim::KittiDefaultCamera().scaled(0.5), settings);
    const std::size_t lap = simulator.frameCount() / 2;
    auto context = simulator.makeContext();
    feature::SiftExtractor sift(kSiftKeypoints);
    const feature::OrbExtractor orb;  // ORB-SLAM2's settings, as the loop detection's ORB
    const auto features = [&](std::size_t frame, VerificationFeatures* orb_features) {
      const cv::Mat image = simulator.render(frame, context.get());
      const feature::GeometricFeatures g = sift.extract(image);
      VerificationFeatures f;
      for (const auto& k : g.keypoints) f.points.push_back(k.pt);
      f.descriptors = g.descriptors.clone();
      const feature::OrbFeatures o = orb.extract(image);
      for (const auto& k : o.keypoints) orb_features->points.push_back(k.pt);
      orb_features->descriptors = o.descriptors.clone();
      return f;
    };
    const std::size_t first = lap / 8;  // along the first long side
    first_lap_ = features(first, &orb_first_lap_);
    second_lap_ = features(first + lap, &orb_second_lap_);
    elsewhere_ = features(first + lap / 2, &orb_elsewhere_);  // the other long side of the block
  }
  // Both sets verified at 20 ORB inliers, the other checks at their defaults.
  static VerificationSettings BothSets() {
    VerificationSettings settings;
    settings.enabled = true;
    settings.features = VerificationFeatureKind::kBoth;
    settings.min_inliers = 20;
    return settings;
  }
  // `query` (and its ORB set) verified against the first lap, the one stored frame.
  static VerificationResult AgainstFirstLap(const VerificationSettings& settings,
                                            const VerificationFeatures& query,
                                            const VerificationFeatures& orb_query) {
    CandidateVerifier verifier(settings);
    verifier.store(first_lap_, orb_first_lap_);
    return verifier.verify(query, orb_query, 0);
  }
  static VerificationFeatures first_lap_, second_lap_, elsewhere_;
  static VerificationFeatures orb_first_lap_, orb_second_lap_, orb_elsewhere_;
};
VerificationFeatures RenderedPairs::first_lap_, RenderedPairs::second_lap_,
    RenderedPairs::elsewhere_, RenderedPairs::orb_first_lap_, RenderedPairs::orb_second_lap_,
    RenderedPairs::orb_elsewhere_;

TEST_F(RenderedPairs, RevisitPassesAndAnotherPlaceFails) {
  const VerificationSettings settings;
  ASSERT_GT(first_lap_.points.size(), 100u);
  const VerificationResult revisit = VerifyPair(second_lap_, first_lap_, settings);
  const VerificationResult other = VerifyPair(elsewhere_, first_lap_, settings);
  EXPECT_GE(revisit.inliers, settings.min_inliers)
      << revisit.matches << " matches, " << revisit.inliers << " inliers";
  EXPECT_LT(other.inliers, settings.min_inliers)
      << other.matches << " matches, " << other.inliers << " inliers";
  EXPECT_LE(revisit.inliers, revisit.matches);
  EXPECT_GT(first_lap_.bytes(), first_lap_.points.size() * 128 * sizeof(float));
}

// The same pairs with the binary ORB descriptors (Hamming matching): the revisit passes with
// more inliers than SIFT's, the other long side of the block does not.
TEST_F(RenderedPairs, OrbFeaturesVerifyWithHammingMatching) {
  VerificationSettings settings;
  settings.features = VerificationFeatureKind::kOrb;
  ASSERT_EQ(orb_first_lap_.descriptors.type(), CV_8U);
  ASSERT_GT(orb_first_lap_.points.size(), first_lap_.points.size() / 2);
  const VerificationResult revisit = VerifyPair(orb_second_lap_, orb_first_lap_, settings);
  const VerificationResult other = VerifyPair(orb_elsewhere_, orb_first_lap_, settings);
  EXPECT_GE(revisit.inliers, settings.min_inliers)
      << revisit.matches << " matches, " << revisit.inliers << " inliers";
  EXPECT_LT(other.inliers, settings.min_inliers)
      << other.matches << " matches, " << other.inliers << " inliers";
  // A Hamming limit of 0 leaves only identical descriptors: far fewer matches.
  VerificationSettings exact = settings;
  exact.max_hamming = 0;
  EXPECT_LT(VerifyPair(orb_second_lap_, orb_first_lap_, exact).matches, revisit.matches / 2);
  // One frame against itself: every descriptor is its own mutual nearest neighbour.
  const VerificationResult self = VerifyPair(orb_first_lap_, orb_first_lap_, settings);
  EXPECT_GT(self.matches, static_cast<int>(orb_first_lap_.points.size()) * 9 / 10);
  EXPECT_THROW(VerifyPair(orb_first_lap_, first_lap_, settings), std::invalid_argument);
  // The homography is fitted only for the planar test.
  EXPECT_EQ(revisit.homography_inliers, 0);
  VerificationSettings planar = settings;
  planar.max_planar_ratio = 0.99;
  const VerificationResult with_h = VerifyPair(orb_second_lap_, orb_first_lap_, planar);
  EXPECT_GT(with_h.homography_inliers, 0);
  EXPECT_LE(with_h.homography_inliers, with_h.matches);
}

// Both sets must pass: the revisit does (SIFT stands in for the merged geometric set), the
// other side of the block does not, and a geometric-set threshold above what the revisit's
// SIFT matches give rejects it although its ORB set passes.
TEST_F(RenderedPairs, BothFeatureSetsMustPass) {
  VerificationSettings settings;
  settings.enabled = true;
  settings.features = VerificationFeatureKind::kBoth;
  settings.min_inliers = 20;
  settings.min_geometric_inliers = 12;
  CandidateVerifier verifier(settings);
  verifier.store(first_lap_, orb_first_lap_);
  const VerificationResult revisit = verifier.verify(second_lap_, orb_second_lap_, 0);
  const VerificationResult other = verifier.verify(elsewhere_, orb_elsewhere_, 0);
  EXPECT_TRUE(verifier.passes(revisit))
      << revisit.inliers << " ORB inliers, " << revisit.geometric_inliers << " geometric";
  EXPECT_GE(revisit.geometric_inliers, settings.min_geometric_inliers);
  EXPECT_FALSE(verifier.passes(other))
      << other.inliers << " ORB inliers, " << other.geometric_inliers << " geometric";
  // The geometric set alone decides when its threshold is above the revisit's inliers; it is
  // matched first, and the ORB set is then not matched at all.
  settings.min_geometric_inliers = revisit.geometric_inliers + 1;
  CandidateVerifier stricter(settings);
  stricter.store(first_lap_, orb_first_lap_);
  const VerificationResult again = stricter.verify(second_lap_, orb_second_lap_, 0);
  EXPECT_EQ(again.geometric_inliers, revisit.geometric_inliers);
  EXPECT_EQ(again.inliers, 0);
  EXPECT_EQ(again.matches, 0);
  EXPECT_FALSE(stricter.passes(again));
}

// The ORB set alone when the geometric set fails: with a geometric-set threshold above what
// the revisit's SIFT matches give, the revisit passes on its ORB inliers when the ORB-only
// count is at most its own, fails above it, and the other side of the block (few ORB
// inliers) fails at that count though its ORB set is now matched too.
TEST_F(RenderedPairs, OrbSetAlonePassesWhenTheGeometricSetFails) {
  VerificationSettings settings = BothSets();
  const VerificationResult revisit = AgainstFirstLap(settings, second_lap_, orb_second_lap_);
  const VerificationResult other_orb = VerifyPair(orb_elsewhere_, orb_first_lap_, settings);
  ASSERT_GT(revisit.inliers, other_orb.inliers);
  settings.min_geometric_inliers = revisit.geometric_inliers + 1;  // the geometric set fails
  for (const int orb_only : {revisit.inliers, revisit.inliers + 1}) {
    settings.min_orb_only_inliers = orb_only;
    const VerificationResult r = AgainstFirstLap(settings, second_lap_, orb_second_lap_);
    EXPECT_EQ(r.geometric_inliers, revisit.geometric_inliers);
    EXPECT_LT(r.geometric_inliers, settings.min_geometric_inliers);
    EXPECT_EQ(Passes(r, settings), orb_only == revisit.inliers) << r.inliers << " ORB inliers";
  }
  settings.min_orb_only_inliers = revisit.inliers;
  const VerificationResult other = AgainstFirstLap(settings, elsewhere_, orb_elsewhere_);
  EXPECT_FALSE(Passes(other, settings)) << other.inliers << " ORB inliers";
}

// A geometric set too small to judge (fewer points than min_geometric_points in the query or
// the stored frame): with a geometric-set threshold the revisit cannot reach, the revisit
// passes on its ORB set alone once the smaller of the two SIFT sets is under the count, the
// other side of the block still fails on its ORB set, and at the smaller set's own size the
// geometric set is judged again (and fails).
TEST_F(RenderedPairs, OrbSetAloneDecidesWhereTheGeometricSetIsTooSmall) {
  VerificationSettings settings = BothSets();
  const VerificationResult revisit = AgainstFirstLap(settings, second_lap_, orb_second_lap_);
  ASSERT_TRUE(Passes(revisit, settings));
  settings.min_geometric_inliers = revisit.geometric_inliers + 1;  // the geometric set fails
  const int fewest =
      static_cast<int>(std::min(first_lap_.points.size(), second_lap_.points.size()));
  for (const int min_points : {fewest + 1, fewest}) {
    settings.min_geometric_points = min_points;
    const VerificationResult r = AgainstFirstLap(settings, second_lap_, orb_second_lap_);
    const bool judged = min_points <= fewest;
    EXPECT_EQ(r.geometric_judged, judged) << min_points << " points";
    EXPECT_EQ(r.geometric_inliers, judged ? revisit.geometric_inliers : -1);
    EXPECT_EQ(Passes(r, settings), !judged) << r.inliers << " ORB inliers";
    if (!judged) {
      EXPECT_EQ(r.inliers, revisit.inliers);  // the same ORB set, matched alone
      const VerificationResult other = AgainstFirstLap(settings, elsewhere_, orb_elsewhere_);
      EXPECT_FALSE(other.geometric_judged);
      EXPECT_FALSE(Passes(other, settings)) << other.inliers << " ORB inliers";
    }
  }
  // Unjudged, the ORB set alone needs the ORB-only count when that is higher.
  settings.min_geometric_points = fewest + 1;
  settings.min_orb_only_inliers = revisit.inliers + 1;
  EXPECT_FALSE(Passes(AgainstFirstLap(settings, second_lap_, orb_second_lap_), settings));
}

// The geometric set's own ratio test: looser than the ORB set's, it keeps at least as many
// of the revisit's geometric-set matches; stricter, fewer inliers, and a geometric-set
// threshold that Lowe's 0.8 meets then fails, whatever the ORB set gives (it keeps its own).
TEST_F(RenderedPairs, GeometricSetHasItsOwnRatioTest) {
  VerificationSettings settings;
  settings.enabled = true;
  settings.features = VerificationFeatureKind::kBoth;
  settings.min_inliers = 20;
  const auto verify = [&](double geometric_ratio) {
    settings.geometric_ratio = geometric_ratio;
    CandidateVerifier verifier(settings);
    verifier.store(first_lap_, orb_first_lap_);
    return verifier.verify(second_lap_, orb_second_lap_, 0);
  };
  VerificationSettings looser_pair;
  looser_pair.ratio = 0.9;
  EXPECT_GE(VerifyPair(second_lap_, first_lap_, looser_pair).matches,
            VerifyPair(second_lap_, first_lap_, VerificationSettings{}).matches);
  const VerificationResult lowe = verify(0.8);
  const VerificationResult strict = verify(0.3);
  ASSERT_GE(lowe.geometric_inliers, settings.min_geometric_inliers);
  EXPECT_LT(strict.geometric_inliers, lowe.geometric_inliers);
  settings.min_geometric_inliers = lowe.geometric_inliers;
  EXPECT_TRUE(CandidateVerifier(settings).passes(verify(0.8)));
  const VerificationResult strict_fails = verify(0.3);
  EXPECT_FALSE(CandidateVerifier(settings).passes(strict_fails));
  EXPECT_GE(lowe.inliers, settings.min_inliers);  // the ORB set, matched with its own ratio
}

// The inlier ratio: the revisit explains most of its matches, and a ratio above its own
// fails it.
TEST_F(RenderedPairs, InlierRatioTest) {
  VerificationSettings settings;
  settings.features = VerificationFeatureKind::kOrb;
  const VerificationResult revisit = VerifyPair(orb_second_lap_, orb_first_lap_, settings);
  ASSERT_GT(revisit.matches, 0);
  const double ratio = static_cast<double>(revisit.inliers) / revisit.matches;
  EXPECT_GT(ratio, 0.5);
  settings.min_inlier_ratio = ratio - 0.01;
  EXPECT_TRUE(Passes(revisit, settings));
  settings.min_inlier_ratio = ratio + 0.01;
  EXPECT_FALSE(Passes(revisit, settings));
}

TEST(VerificationFeatureKind, ParsesAndSelects) {
  EXPECT_EQ(ParseVerificationFeatureKind("orb"), VerificationFeatureKind::kOrb);
  EXPECT_EQ(ParseVerificationFeatureKind(ToString(VerificationFeatureKind::kGeometric)),
            VerificationFeatureKind::kGeometric);
  EXPECT_THROW(ParseVerificationFeatureKind("sift"), InputError);
  EXPECT_EQ(ParseVerificationFeatureKind("both"), VerificationFeatureKind::kBoth);
  EXPECT_EQ(ToString(VerificationFeatureKind::kBoth), "both");
  // What a verifier stores: the selected set, or both sets.
  VerificationFeatures geometric, orb;
  geometric.points.resize(1);
  orb.points.resize(2);
  const std::size_t point = sizeof(cv::Point2f);
  for (const auto& [kind, bytes] :
       {std::pair{VerificationFeatureKind::kOrb, 2 * point},
        std::pair{VerificationFeatureKind::kGeometric, 1 * point},
        std::pair{VerificationFeatureKind::kBoth, 3 * point}}) {
    VerificationSettings settings;
    settings.enabled = true;
    settings.features = kind;
    CandidateVerifier verifier(settings);
    verifier.store(geometric, orb);
    EXPECT_EQ(verifier.storedBytes(), bytes) << ToString(kind);
  }
}

TEST_F(RenderedPairs, TooFewFeaturesGiveNoInliers) {
  VerificationFeatures few;
  few.points.assign(first_lap_.points.begin(), first_lap_.points.begin() + 5);
  few.descriptors = first_lap_.descriptors.rowRange(0, 5).clone();
  EXPECT_EQ(VerifyPair(few, first_lap_, VerificationSettings{}).inliers, 0);
}

// Hand-made words that say "same place" for both queries; only the features differ, so the
// verification alone decides: the true revisit is a loop, the look-alike is not.
bow::BowVector Place(int p) {
  std::vector<bow::WordWeight> items;
  for (int i = 0; i < 50; ++i) items.push_back({static_cast<bow::WordId>(p * 50 + i), 1.0 / 50});
  return bow::BowVector::FromUnsorted(std::move(items), false);
}

TEST_F(RenderedPairs, HgiDetectorKeepsOnlyVerifiedCandidates) {
  HgiLoopSettings settings;
  settings.verification.enabled = true;
  const auto words = [](std::size_t frame, int place, const VerificationFeatures& f) {
    LoopWords w;
    w.frame = frame;
    w.geometric = Place(place);
    w.salient = Place(place);
    w.features = f;
    return w;
  };
  for (const bool true_revisit : {true, false}) {
    HgiLoopDetector detector(bow::Scoring::kL1, bow::Scoring::kL1, settings);
    std::size_t frame = 1;
    for (int p = 0; p < 20; ++p, frame += 3)
      detector.process(words(frame, p, p == 3 ? first_lap_ : VerificationFeatures{}));
    const LoopQuery q = detector.process(words(frame, 3, true_revisit ? second_lap_ : elsewhere_));
    EXPECT_GE(q.inliers, 0);  // the best candidate's inliers, passed or not
    EXPECT_EQ(q.accepted, true_revisit) << "inliers " << q.inliers;
    EXPECT_EQ(q.match, 1 + 3 * 3);
    EXPECT_GE(q.verified_candidates, 1);
    if (true_revisit) {
      EXPECT_GE(q.inliers, settings.verification.min_inliers);
    }
  }
}

// With ORB verification the detector verifies with LoopWords::orb_features and ignores the
// merged geometric set (left empty here: it would give no inliers).
TEST_F(RenderedPairs, HgiDetectorVerifiesWithTheOrbFeaturesWhenAsked) {
  HgiLoopSettings settings;
  settings.verification.enabled = true;
  settings.verification.features = VerificationFeatureKind::kOrb;
  for (const bool true_revisit : {true, false}) {
    HgiLoopDetector detector(bow::Scoring::kL1, bow::Scoring::kL1, settings);
    std::size_t frame = 1;
    for (int p = 0; p < 20; ++p, frame += 3) {
      LoopWords w;
      w.frame = frame;
      w.geometric = w.salient = Place(p);
      if (p == 3) w.orb_features = orb_first_lap_;
      detector.process(w);
    }
    LoopWords w;
    w.frame = frame;
    w.geometric = w.salient = Place(3);
    w.orb_features = true_revisit ? orb_second_lap_ : orb_elsewhere_;
    const LoopQuery q = detector.process(w);
    EXPECT_EQ(q.accepted, true_revisit) << "inliers " << q.inliers;
    EXPECT_EQ(q.match, 1 + 3 * 3);
  }
}

// Two stored frames of the revisited place pass the verification: the one scoring higher on
// words holds only part of the features (fewer inliers). First-passing picks it; most-inliers
// picks the other.
TEST_F(RenderedPairs, MostInliersPicksTheBetterVerifiedCandidate) {
  std::vector<bow::WordWeight> half;
  for (int i = 0; i < 25; ++i) half.push_back({static_cast<bow::WordId>(3 * 50 + i), 1.0 / 50});
  for (int i = 0; i < 25; ++i) half.push_back({static_cast<bow::WordId>(4 * 50 + i), 1.0 / 50});
  const bow::BowVector partly_place_3 = bow::BowVector::FromUnsorted(std::move(half), false);
  const VerificationFeatures part = FirstFeatures(orb_first_lap_, orb_first_lap_.points.size() / 2);
  for (const bool most_inliers : {false, true}) {
    HgiLoopSettings settings;
    settings.verification.enabled = true;
    settings.verification.features = VerificationFeatureKind::kOrb;
    settings.verification.most_inliers = most_inliers;
    HgiLoopDetector detector(bow::Scoring::kL1, bow::Scoring::kL1, settings);
    std::size_t frame = 1;
    for (int p = 0; p < 20; ++p, frame += 3) {
      LoopWords w;
      w.frame = frame;
      w.geometric = w.salient = p == 2 ? partly_place_3 : Place(p);
      if (p == 2) w.orb_features = orb_first_lap_;  // all features, lower word score
      if (p == 3) w.orb_features = part;            // half of them, the higher word score
      detector.process(w);
    }
    LoopWords w;
    w.frame = frame;
    w.geometric = w.salient = Place(3);
    w.orb_features = orb_second_lap_;
    const LoopQuery q = detector.process(w);
    ASSERT_TRUE(q.eligible) << "inliers " << q.inliers;
    EXPECT_EQ(q.match, most_inliers ? 1 + 2 * 3 : 1 + 3 * 3);
    EXPECT_GE(q.verified_candidates, most_inliers ? 2 : 1);
    // Every verified candidate is listed, the best score first; the reported one passed.
    ASSERT_EQ(q.checks.size(), static_cast<std::size_t>(q.verified_candidates));
    EXPECT_EQ(q.checks.front().match, 1 + 3 * 3);
    const auto reported = std::find_if(q.checks.begin(), q.checks.end(),
                                       [&](const CandidateCheck& c) { return c.match == q.match; });
    ASSERT_NE(reported, q.checks.end());
    EXPECT_TRUE(reported->passed);
    EXPECT_EQ(reported->inliers, q.inliers);
    EXPECT_DOUBLE_EQ(reported->score, q.score);
  }
}

TEST(Passes, NeedsTheInliersAndNoPlanarExplanation) {
  VerificationSettings settings;
  settings.min_inliers = 20;
  VerificationResult r;
  r.inliers = 19;
  EXPECT_FALSE(Passes(r, settings));
  r.inliers = 40;
  r.homography_inliers = 36;
  EXPECT_TRUE(Passes(r, settings));  // planar test off (ratio 1)
  settings.max_planar_ratio = 0.8;
  EXPECT_FALSE(Passes(r, settings));  // 36 > 0.8 * 40: one plane explains the matches
  r.homography_inliers = 30;
  EXPECT_TRUE(Passes(r, settings));
}

// Both sets: the geometric set's inliers, or with the ORB-only count that many ORB inliers.
TEST(Passes, BothSetsOrTheOrbSetAlone) {
  VerificationSettings settings;
  settings.features = VerificationFeatureKind::kBoth;
  settings.min_inliers = 30;
  settings.min_geometric_inliers = 10;
  VerificationResult r;
  r.inliers = 120;
  r.geometric_inliers = 9;
  EXPECT_FALSE(Passes(r, settings));  // ORB-only off
  settings.min_orb_only_inliers = 100;
  EXPECT_TRUE(Passes(r, settings));
  r.inliers = 99;
  EXPECT_FALSE(Passes(r, settings));
  r.geometric_inliers = 10;
  EXPECT_TRUE(Passes(r, settings));  // both sets pass: the ordinary 30 ORB inliers suffice
  settings.min_orb_only_inliers = 0;
  r.geometric_inliers = -1;
  EXPECT_FALSE(Passes(r, settings));
  r.geometric_judged = false;  // too few points to judge: the ORB set's inliers alone
  r.inliers = 30;
  EXPECT_TRUE(Passes(r, settings));
  r.inliers = 29;
  EXPECT_FALSE(Passes(r, settings));
  settings.min_orb_only_inliers = 100;  // unjudged, the ORB-only count when it is higher
  r.inliers = 99;
  EXPECT_FALSE(Passes(r, settings));
  r.inliers = 100;
  EXPECT_TRUE(Passes(r, settings));
}

}  // namespace
}  // namespace hgi::loop
