#include "hgi/bow/training.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "hgi/bow/bow_test_util.h"

namespace hgi::bow {
namespace {

constexpr int kClusters = 10;
constexpr int kPerCluster = 60;

// Splits the rows into `images` training images, interleaved so every image sees every cluster.
std::vector<cv::Mat> AsImages(const cv::Mat& rows, int images) {
  std::vector<cv::Mat> out(static_cast<std::size_t>(images));
  for (int r = 0; r < rows.rows; ++r)
    out[static_cast<std::size_t>(r % images)].push_back(rows.row(r));
  return out;
}

template <class Traits>
void ExpectClustersRecovered(int noise) {
  cv::Mat centres;
  const cv::Mat rows =
      testing::ClusteredDescriptors<Traits>(kClusters, kPerCluster, noise, 7, &centres);
  TrainingSettings s;
  s.branching = kClusters;
  s.depth = 1;
  const Vocabulary<Traits> v = TrainVocabulary<Traits>(AsImages(rows, 5), s);
  ASSERT_EQ(v.numWords(), std::size_t(kClusters));
  // Every member of a cluster lands on the same word, and distinct clusters on distinct words.
  std::set<WordId> words;
  for (int c = 0; c < kClusters; ++c) {
    const WordId w = v.wordOf(rows.ptr<typename Traits::Value>(c * kPerCluster));
    words.insert(w);
    for (int m = 1; m < kPerCluster; ++m)
      ASSERT_EQ(v.wordOf(rows.ptr<typename Traits::Value>(c * kPerCluster + m)), w)
          << "cluster " << c;
    // The word's centroid is (close to) the true centre.
    EXPECT_EQ(v.wordOf(centres.ptr<typename Traits::Value>(c)), w);
  }
  EXPECT_EQ(words.size(), std::size_t(kClusters));
}

TEST(Training, RecoversBinaryClusters) { ExpectClustersRecovered<BinaryDescriptor256>(20); }
TEST(Training, RecoversFloatClusters) { ExpectClustersRecovered<FloatDescriptor256>(50); }
TEST(Training, RecoversByteClusters) { ExpectClustersRecovered<ByteDescriptor128>(20); }

TEST(Training, SecondLevelSplitsEachClusterUnderItsOwnNode) {
  const cv::Mat rows =
      testing::ClusteredDescriptors<BinaryDescriptor256>(kClusters, kPerCluster, 20, 3);
  TrainingSettings s;
  s.branching = kClusters;
  s.depth = 2;
  const OrbVocabulary v = TrainVocabulary<BinaryDescriptor256>(AsImages(rows, 4), s);
  EXPECT_EQ(v.children(0).size(), std::size_t(kClusters));
  for (int c = 0; c < kClusters; ++c) {
    NodeId first_node = kNoNode;
    for (int m = 0; m < kPerCluster; ++m) {
      NodeId node;
      v.wordOf(rows.ptr<std::uint8_t>(c * kPerCluster + m), 1, &node);
      if (m == 0) first_node = node;
      ASSERT_EQ(node, first_node);
      ASSERT_EQ(v.parent(node), 0u);
    }
  }
}

TEST(Training, IdfWeightsAreLnOfImagesOverImagesWithTheWord) {
  // Two clusters: A in all 4 images, B in one image only.
  const cv::Mat rows = testing::ClusteredDescriptors<ByteDescriptor128>(2, 8, 5, 11);
  std::vector<cv::Mat> images(4);
  for (int r = 0; r < 8; ++r) images[static_cast<std::size_t>(r % 4)].push_back(rows.row(r));
  for (int r = 8; r < 16; ++r) images[0].push_back(rows.row(r));
  TrainingSettings s;
  s.branching = 2;
  s.depth = 1;
  const SalientVocabulary v = TrainVocabulary<ByteDescriptor128>(images, s);
  ASSERT_EQ(v.numWords(), 2u);
  const WordId a = v.wordOf(rows.ptr<std::uint8_t>(0)), b = v.wordOf(rows.ptr<std::uint8_t>(8));
  EXPECT_DOUBLE_EQ(v.wordWeight(a), 0.0);  // ln(4/4): a stop word
  EXPECT_DOUBLE_EQ(v.wordWeight(b), std::log(4.0));
}

TEST(Training, ResultDependsOnTheSeedNotOnTheThreadCount) {
  const cv::Mat rows = testing::RandomDescriptors<BinaryDescriptor256>(3000, 5);
  TrainingSettings s;
  s.branching = 5;
  s.depth = 3;
  s.threads = 1;
  const auto images = AsImages(rows, 10);
  const OrbVocabulary one = TrainVocabulary<BinaryDescriptor256>(images, s);
  s.threads = 3;
  const OrbVocabulary three = TrainVocabulary<BinaryDescriptor256>(images, s);
  EXPECT_TRUE(one == three);
  s.seed = 2;
  EXPECT_FALSE(one == TrainVocabulary<BinaryDescriptor256>(images, s));
}

TEST(Training, SmallNodesGetOneChildPerDescriptorAndProgressIsReported) {
  const cv::Mat rows = testing::RandomDescriptors<FloatDescriptor256>(7, 1);
  TrainingSettings s;  // k 10 > 7 descriptors
  std::size_t last_done = 0, last_total = 0;
  const SuperPointVocabulary v = TrainVocabulary<FloatDescriptor256>(
      {rows}, s,
      [&](std::size_t done, std::size_t total) { last_done = done, last_total = total; });
  EXPECT_EQ(v.numWords(), 7u);
  EXPECT_EQ(v.numNodes(), 8u);
  EXPECT_EQ(last_done, last_total);
  EXPECT_GT(last_total, 0u);
}

TEST(Training, RefusesBadInput) {
  TrainingSettings s;
  EXPECT_THROW(TrainVocabulary<BinaryDescriptor256>({}, s), std::invalid_argument);
  EXPECT_THROW(TrainVocabulary<BinaryDescriptor256>({cv::Mat(5, 31, CV_8U, cv::Scalar(0))}, s),
               std::invalid_argument);
  EXPECT_THROW(TrainVocabulary<FloatDescriptor256>({cv::Mat(5, 256, CV_8U, cv::Scalar(0))}, s),
               std::invalid_argument);
  s.branching = 1;
  EXPECT_THROW(TrainVocabulary<BinaryDescriptor256>({cv::Mat(5, 32, CV_8U, cv::Scalar(0))}, s),
               std::invalid_argument);
}

}  // namespace
}  // namespace hgi::bow
