#include "hgi/bow/database.h"

#include <gtest/gtest.h>

#include "hgi/bow/bow_test_util.h"

namespace hgi::bow {
namespace {

using testing::RandomDescriptors;
using testing::RandomVocabulary;

class DatabaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int i = 0; i < kImages; ++i) {
      images.push_back(
          RandomDescriptors<BinaryDescriptor256>(300, 100 + static_cast<std::uint64_t>(i)));
      BowVector bow;
      FeatureVector fv;
      vocabulary.transform(images.back(), 2, &bow, &fv);
      bows.push_back(bow);
      features.push_back(fv);
    }
  }
  static constexpr int kImages = 30;
  OrbVocabulary vocabulary = RandomVocabulary<BinaryDescriptor256>(10, 4, 1);
  std::vector<cv::Mat> images;
  std::vector<BowVector> bows;
  std::vector<FeatureVector> features;
};

TEST_F(DatabaseTest, QueryRanksTheSameImageFirstWithTheVocabularysScores) {
  Database db(vocabulary.scoring());
  for (int i = 0; i < kImages; ++i)
    EXPECT_EQ(db.add(bows[std::size_t(i)], features[std::size_t(i)]), EntryId(i));
  EXPECT_EQ(db.size(), std::size_t(kImages));
  for (int i = 0; i < kImages; ++i) {
    const auto results = db.query(bows[std::size_t(i)], 5);
    ASSERT_EQ(results.size(), 5u);
    EXPECT_EQ(results[0].entry, EntryId(i));
    EXPECT_NEAR(results[0].score, 1.0, 1e-12);
    EXPECT_EQ(results[0].shared_words, bows[std::size_t(i)].size());
    for (std::size_t r = 1; r < results.size(); ++r) {
      EXPECT_LE(results[r].score, results[r - 1].score);
      EXPECT_NEAR(results[r].score, vocabulary.score(bows[std::size_t(i)], bows[results[r].entry]),
                  1e-12);
    }
  }
  EXPECT_TRUE(db.featureVector(3) == features[3]);
  EXPECT_EQ(db.bowVector(3).size(), bows[3].size());
}

TEST_F(DatabaseTest, QueryReturnsEveryEntrySharingAWordAndHonoursMaxId) {
  Database db;
  for (const BowVector& b : bows) db.add(b);
  const auto all = db.query(bows[0], 1000);
  std::size_t sharing = 0;
  for (int i = 0; i < kImages; ++i)
    sharing += vocabulary.score(bows[0], bows[std::size_t(i)]) > 0 ? 1 : 0;
  EXPECT_EQ(all.size(), sharing);
  for (const QueryResult& r : db.query(bows[20], 1000, 9)) EXPECT_LE(r.entry, 9u);
  EXPECT_TRUE(db.query(BowVector(), 10).empty());
}

TEST_F(DatabaseTest, RemovedEntriesLeaveTheIndexAndOthersKeepTheirScores) {
  Database db;
  for (const BowVector& b : bows) db.add(b);
  const auto before = db.query(bows[7], 1000);
  const std::size_t postings = db.numPostings();
  for (EntryId id : {7u, 0u, 29u, 12u}) db.remove(id);
  EXPECT_EQ(db.size(), std::size_t(kImages - 4));
  EXPECT_EQ(db.numPostings(),
            postings - bows[7].size() - bows[0].size() - bows[29].size() - bows[12].size());
  EXPECT_FALSE(db.contains(7));
  EXPECT_THROW(db.remove(7), std::out_of_range);
  EXPECT_THROW(db.featureVector(7), std::out_of_range);
  const auto after = db.query(bows[7], 1000);
  std::size_t kept = 0;
  for (const QueryResult& b : before) {
    if (b.entry == 7 || b.entry == 0 || b.entry == 29 || b.entry == 12) continue;
    ASSERT_LT(kept, after.size());
    EXPECT_EQ(after[kept].entry, b.entry);
    EXPECT_DOUBLE_EQ(after[kept].score, b.score);
    ++kept;
  }
  EXPECT_EQ(kept, after.size());
  // Stored vectors of the survivors are intact after the postings moved around.
  for (EntryId id : {1u, 13u, 28u}) {
    const BowVector stored = db.bowVector(id);
    ASSERT_EQ(stored.size(), bows[id].size());
    for (std::size_t w = 0; w < stored.size(); ++w) {
      EXPECT_EQ(stored.entries()[w].word, bows[id].entries()[w].word);
      EXPECT_EQ(stored.entries()[w].weight, bows[id].entries()[w].weight);
    }
  }
  // Ids are not reused.
  EXPECT_EQ(db.add(bows[7]), EntryId(kImages));
  EXPECT_EQ(db.query(bows[7], 1)[0].entry, EntryId(kImages));
}

TEST_F(DatabaseTest, RemovingEverythingEmptiesTheIndex) {
  Database db;
  for (const BowVector& b : bows) db.add(b);
  for (int i = kImages - 1; i >= 0; i -= 2) db.remove(EntryId(i));
  for (int i = 0; i < kImages; i += 2) db.remove(EntryId(i));
  EXPECT_TRUE(db.empty());
  EXPECT_EQ(db.numPostings(), 0u);
  EXPECT_TRUE(db.query(bows[3], 10).empty());
  db.clear();
  EXPECT_EQ(db.nextId(), 0u);
}

TEST(Database, L2AndCosineScoresMatchTheVocabulary) {
  for (Scoring scoring : {Scoring::kL2, Scoring::kCosine}) {
    const SalientVocabulary v = RandomVocabulary<ByteDescriptor128>(6, 3, 2, false, scoring);
    Database db(scoring);
    std::vector<BowVector> bows;
    for (int i = 0; i < 8; ++i)
      bows.push_back(v.transform(RandomDescriptors<ByteDescriptor128>(200, 40 + i)));
    for (const BowVector& b : bows) db.add(b);
    for (const QueryResult& r : db.query(bows[2], 8))
      EXPECT_NEAR(r.score, v.score(bows[2], bows[r.entry]), 1e-9);
    EXPECT_EQ(db.query(bows[2], 1)[0].entry, 2u);
  }
}

}  // namespace
}  // namespace hgi::bow
