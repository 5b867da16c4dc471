// Place recognition end to end: train a vocabulary on some synthetic scenes, store other
// scenes in a database, and query with revisits of those scenes (the same place under a small
// homography, brightness change and noise). The true place must come first far more often
// than chance. Uses generated images until the rendered city (`hgi_slam sim`) is available.

#include <gtest/gtest.h>

#include "hgi/bow/bow_test_util.h"
#include "hgi/bow/database.h"
#include "hgi/bow/stand_in_features.h"
#include "hgi/bow/training.h"

namespace hgi::bow {
namespace {

constexpr int kPlaces = 20;
constexpr std::uint64_t kTrainingSeedBase = 1000;  // training scenes differ from the places
constexpr std::uint64_t kRevisitSeedBase = 500;

template <class Traits>
void ExpectRevisitsFoundFirst(cv::Size size, int features, int training_scenes, int depth) {
  const DescriptorType type = Traits::kType;
  std::vector<cv::Mat> training;
  for (int i = 0; i < training_scenes; ++i)
    training.push_back(ExtractTrainingDescriptors(
        type, testing::TexturedScene(kTrainingSeedBase + std::uint64_t(i), size), features));
  TrainingSettings settings = DefaultTrainingSettings(type);
  settings.depth = depth;
  const Vocabulary<Traits> v = TrainVocabulary<Traits>(training, settings);

  Database db(v.scoring());
  std::vector<cv::Mat> scenes;
  for (int p = 0; p < kPlaces; ++p) {
    scenes.push_back(testing::TexturedScene(std::uint64_t(p), size));
    db.add(v.transform(ExtractTrainingDescriptors(type, scenes.back(), features)));
  }
  int first = 0;
  double true_score = 0, best_other = 0;
  for (int p = 0; p < kPlaces; ++p) {
    const cv::Mat revisit =
        testing::Revisit(scenes[std::size_t(p)], kRevisitSeedBase + std::uint64_t(p));
    const auto results =
        db.query(v.transform(ExtractTrainingDescriptors(type, revisit, features)), 2);
    ASSERT_EQ(results.size(), 2u);
    if (results[0].entry == EntryId(p)) {
      ++first;
      true_score += results[0].score;
      best_other += results[1].score;
    }
  }
  // Chance would put the true place first once in kPlaces queries.
  EXPECT_GE(first, kPlaces * 9 / 10) << ToString(type) << ": " << first << " of " << kPlaces;
  ::testing::Test::RecordProperty(ToString(type) + "_first", first);
  // The true place stands out from the best of the others (scores of places sharing nothing but
  // the synthetic texture statistics).
  EXPECT_GT(true_score, 1.2 * best_other);
}

TEST(Retrieval, OrbRevisitsRankTheTruePlaceFirst) {
  ExpectRevisitsFoundFirst<BinaryDescriptor256>({640, 480}, 1000, 20, 4);
}
TEST(Retrieval, SalientStandInRevisitsRankTheTruePlaceFirst) {
  ExpectRevisitsFoundFirst<ByteDescriptor128>({320, 240}, 500, 10, 3);
}
TEST(Retrieval, SuperPointStandInRevisitsRankTheTruePlaceFirst) {
  ExpectRevisitsFoundFirst<FloatDescriptor256>({320, 240}, 300, 8, 3);
}

}  // namespace
}  // namespace hgi::bow
