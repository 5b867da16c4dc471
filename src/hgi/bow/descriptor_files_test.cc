#include "hgi/bow/descriptor_files.h"

#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "hgi/bow/bow_test_util.h"
#include "hgi/bow/training_set.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::bow {
namespace {

namespace fs = std::filesystem;
using hgi::testing::TempDir;

bool SameMat(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0);
}

TEST(DescriptorFiles, NpyAndFileStorageRoundTrip) {
  TempDir dir;
  const cv::Mat bytes = testing::RandomDescriptors<ByteDescriptor128>(17, 1);
  const cv::Mat floats = testing::RandomDescriptors<FloatDescriptor256>(9, 2);
  for (const char* name : {"a.npy", "a.yml.gz", "a.xml"}) {
    WriteDescriptorFile(dir.file(name), bytes);
    EXPECT_TRUE(SameMat(ReadDescriptorFile(dir.file(name)), bytes)) << name;
    WriteDescriptorFile(dir.file(name), floats);
    EXPECT_TRUE(SameMat(ReadDescriptorFile(dir.file(name)), floats)) << name;
  }
  WriteDescriptorFile(dir.file("empty.npy"), cv::Mat(0, 32, CV_8U));
  EXPECT_EQ(ReadDescriptorFile(dir.file("empty.npy")).rows, 0);
}

TEST(DescriptorFiles, RefusesMalformedFiles) {
  TempDir dir;
  std::ofstream(dir.file("bad.npy")) << "not numpy";
  EXPECT_THROW(ReadDescriptorFile(dir.file("bad.npy")), InputError);
  WriteDescriptorFile(dir.file("t.npy"), cv::Mat(10, 32, CV_8U, cv::Scalar(1)));
  std::string bytes;
  {
    std::ifstream in(dir.file("t.npy"), std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir.file("short.npy"), std::ios::binary) << bytes.substr(0, bytes.size() - 5);
  EXPECT_THROW(ReadDescriptorFile(dir.file("short.npy")), InputError);
  {
    cv::FileStorage other(dir.file("other.yml"), cv::FileStorage::WRITE);
    other << "points" << cv::Mat(cv::Mat::eye(3, 3, CV_32F));
  }
  EXPECT_THROW(ReadDescriptorFile(dir.file("other.yml")), InputError);
}

TEST(TrainingSet, CollectsImagesFoldersAndDescriptorFilesWithinTheBudget) {
  TempDir dir;
  fs::create_directories(dir.path() / "images");
  fs::create_directories(dir.path() / "descriptors");
  for (int i = 0; i < 4; ++i) {
    cv::imwrite((dir.path() / "images" / (std::to_string(i) + ".png")).string(),
                testing::TexturedScene(std::uint64_t(i), {320, 240}));
    WriteDescriptorFile((dir.path() / "descriptors" / (std::to_string(i) + ".npy")).string(),
                        testing::RandomDescriptors<BinaryDescriptor256>(50, std::uint64_t(i)));
  }
  TrainingSetOptions o;
  o.features_per_image = 300;
  o.max_descriptors = 900;
  o.max_images = 6;  // of 9 found: 150 descriptors each at most
  const fs::path images = dir.path() / "images";
  const TrainingSet set = CollectTrainingSet(
      {images.string(), (dir.path() / "descriptors").string(), (images / "0.png").string()}, o);
  EXPECT_EQ(set.images_found, 9u);
  ASSERT_EQ(set.images.size(), 6u);
  EXPECT_LE(set.descriptors_kept, 900u);
  for (const cv::Mat& m : set.images) {
    EXPECT_LE(m.rows, 150);
    EXPECT_EQ(m.cols, 32);
  }
  EXPECT_GT(set.descriptors_extracted, set.descriptors_kept);
  EXPECT_NE(set.source.find("descriptor files"), std::string::npos);
}

TEST(TrainingSet, AddsSyntheticScenes) {
  TrainingSetOptions o;
  o.synthetic_scenes = 2;
  o.features_per_image = 100;
  const TrainingSet set = CollectTrainingSet({}, o);
  ASSERT_EQ(set.images.size(), 2u);
  EXPECT_EQ(set.images[0].cols, 32);
  EXPECT_GT(set.images[1].rows, 50);
  EXPECT_NE(set.source.find("2 synthetic scenes"), std::string::npos);
}

TEST(TrainingSet, RefusesMissingInputsAndMistypedDescriptorFiles) {
  TempDir dir;
  EXPECT_THROW(CollectTrainingSet({dir.file("missing")}, {}), InputError);
  WriteDescriptorFile(dir.file("f.npy"), testing::RandomDescriptors<FloatDescriptor256>(5, 1));
  TrainingSetOptions o;
  o.type = DescriptorType::kBinary256;
  try {
    CollectTrainingSet({dir.file("f.npy")}, o);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs 32 uint8"), std::string::npos) << e.what();
  }
  o.type = DescriptorType::kFloat256;
  EXPECT_EQ(CollectTrainingSet({dir.file("f.npy")}, o).descriptors_kept, 5u);
}

}  // namespace
}  // namespace hgi::bow
