#include "hgi/bow/vocabulary.h"

#include <gtest/gtest.h>

#include "hgi/bow/bow_test_util.h"

namespace hgi::bow {
namespace {

using testing::RandomDescriptors;
using testing::RandomVocabulary;

TEST(Vocabulary, IdenticalImagesScoreOneUnderEveryScoring) {
  for (Scoring scoring : {Scoring::kL1, Scoring::kL2, Scoring::kCosine}) {
    const OrbVocabulary v = RandomVocabulary<BinaryDescriptor256>(10, 3, 1, false, scoring);
    const cv::Mat d = RandomDescriptors<BinaryDescriptor256>(500, 2);
    const BowVector a = v.transform(d), b = v.transform(d.clone());
    ASSERT_FALSE(a.empty());
    EXPECT_NEAR(v.score(a, b), 1.0, 1e-12) << ToString(scoring);
  }
}

// Two random descriptors that fall on different words.
std::pair<cv::Mat, cv::Mat> TwoWords(const OrbVocabulary& v, std::uint64_t seed) {
  const cv::Mat d = RandomDescriptors<BinaryDescriptor256>(100, seed);
  for (int r = 1; r < d.rows; ++r)
    if (v.wordOf(d.ptr<std::uint8_t>(r)) != v.wordOf(d.ptr<std::uint8_t>(0)))
      return {d.row(0), d.row(r)};
  return {};
}

TEST(Vocabulary, ImagesWithNoSharedWordScoreZero) {
  const OrbVocabulary v = RandomVocabulary<BinaryDescriptor256>(4, 2, 3);
  const auto [x, y] = TwoWords(v, 4);
  cv::Mat a, b;
  for (int r = 0; r < 5; ++r) a.push_back(x), b.push_back(y);
  const BowVector va = v.transform(a), vb = v.transform(b);
  ASSERT_EQ(va.size(), 1u);
  ASSERT_EQ(vb.size(), 1u);
  EXPECT_NE(va.entries()[0].word, vb.entries()[0].word);
  EXPECT_DOUBLE_EQ(va.entries()[0].weight, 1.0);
  for (Scoring scoring : {Scoring::kL1, Scoring::kL2, Scoring::kCosine})
    EXPECT_EQ(Score(va, vb, scoring), 0.0);
}

TEST(Vocabulary, L1ScoreIsDbow2sOneMinusHalfTheL1Distance) {
  const SalientVocabulary v = RandomVocabulary<ByteDescriptor128>(8, 3, 4);
  const cv::Mat d1 = RandomDescriptors<ByteDescriptor128>(300, 5);
  cv::Mat d2 = RandomDescriptors<ByteDescriptor128>(300, 6);
  d1.rowRange(0, 150).copyTo(d2.rowRange(0, 150));  // half the features shared
  const BowVector a = v.transform(d1), b = v.transform(d2);
  EXPECT_NEAR(a.l1Norm(), 1.0, 1e-12);
  double l1_distance = 0;
  for (WordId w = 0; w < v.numWords(); ++w) l1_distance += std::abs(a.weight(w) - b.weight(w));
  const double s = v.score(a, b);
  EXPECT_NEAR(s, 1.0 - 0.5 * l1_distance, 1e-12);
  EXPECT_GT(s, 0.2);
  EXPECT_LT(s, 0.9);
}

TEST(Vocabulary, TfIdfWeightIsCountTimesIdfBeforeNormalising) {
  const OrbVocabulary v = RandomVocabulary<BinaryDescriptor256>(3, 2, 8);
  const auto [x, y] = TwoWords(v, 9);
  cv::Mat d;
  d.push_back(x), d.push_back(x), d.push_back(y);  // word of x twice, word of y once
  const WordId wx = v.wordOf(x.ptr<std::uint8_t>()), wy = v.wordOf(y.ptr<std::uint8_t>());
  const BowVector bow = v.transform(d);
  const double a = 2 * v.wordWeight(wx), b = v.wordWeight(wy);
  EXPECT_NEAR(bow.weight(wx), a / (a + b), 1e-12);
  EXPECT_NEAR(bow.weight(wy), b / (a + b), 1e-12);
}

TEST(Vocabulary, FeatureVectorGroupsFeaturesByTheirNodeLevelsUpFromTheLeaves) {
  const SuperPointVocabulary v = RandomVocabulary<FloatDescriptor256>(4, 3, 9);
  const cv::Mat d = RandomDescriptors<FloatDescriptor256>(200, 10);
  BowVector bow;
  FeatureVector fv;
  v.transform(d, 2, &bow, &fv);  // nodes at depth 3 - 2 = 1: the root's children
  EXPECT_TRUE(bow == v.transform(d));
  std::size_t features = 0;
  for (const NodeFeatures& nf : fv) {
    EXPECT_EQ(v.parent(nf.node), 0u);
    for (std::uint32_t f : nf.features) {
      NodeId node;
      v.wordOf(d.ptr<float>(static_cast<int>(f)), 1, &node);
      EXPECT_EQ(node, nf.node);
    }
    features += nf.features.size();
  }
  EXPECT_EQ(features, 200u);
  v.transform(d, 0, nullptr, &fv);  // levels_up 0: the words' own nodes
  for (const NodeFeatures& nf : fv) EXPECT_TRUE(v.isLeaf(nf.node));
  v.transform(d, 5, nullptr, &fv);  // above the root: everything under the root
  ASSERT_EQ(fv.size(), 1u);
  EXPECT_EQ(fv.entries()[0].node, 0u);
}

TEST(Vocabulary, DescendsToTheClosestChildWithTiesToTheFirst) {
  // Root with two leaves holding the same descriptor: DBoW2 picks the first.
  std::vector<NodeId> parents{kNoNode, 0, 0};
  std::vector<std::uint8_t> descriptors(3 * 32, 0);
  const OrbVocabulary v({2, 1}, parents, descriptors, {1.0, 1.0});
  std::uint8_t probe[32] = {};
  EXPECT_EQ(v.wordOf(probe), 0u);
}

TEST(Vocabulary, RefusesDescriptorsOfTheWrongType) {
  const OrbVocabulary v = RandomVocabulary<BinaryDescriptor256>(3, 2, 1);
  EXPECT_THROW(v.transform(cv::Mat(4, 31, CV_8U, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(v.transform(cv::Mat(4, 32, CV_32F, cv::Scalar(0))), std::invalid_argument);
  EXPECT_TRUE(v.transform(cv::Mat()).empty());
  EXPECT_TRUE(OrbVocabulary().transform(cv::Mat(4, 32, CV_8U, cv::Scalar(0))).empty());
}

TEST(Vocabulary, RefusesArraysThatAreNotATree) {
  const std::vector<std::uint8_t> d(3 * 32, 0);
  EXPECT_THROW(OrbVocabulary({2, 1}, {0, 0, 0}, d, {1, 1}), std::invalid_argument);  // no root
  EXPECT_THROW(OrbVocabulary({2, 1}, {kNoNode, 2, 0}, d, {1, 1}),
               std::invalid_argument);  // forward parent
  EXPECT_THROW(OrbVocabulary({2, 1}, {kNoNode, 0, 0}, d, {1}), std::invalid_argument);  // weights
  EXPECT_THROW(OrbVocabulary({2, 1}, {kNoNode, 0}, d, {1}), std::invalid_argument);  // descriptors
}

}  // namespace
}  // namespace hgi::bow
