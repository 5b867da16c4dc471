// `hgi_slam vocab train|info|convert` end to end through the executable (kept with the bow
// tests, so that `ctest -L bow` covers the command).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "hgi/bow/bow_test_util.h"
#include "hgi/bow/descriptor_files.h"
#include "hgi/bow/file_bytes.h"
#include "hgi/bow/vocabulary_io.h"
#include "test_data.h"

namespace hgi::apps {
namespace {

using hgi::testing::RunHgiSlam;
using hgi::testing::TempDir;

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(VocabCommand, TrainsInspectsAndConvertsAnOrbVocabulary) {
  TempDir dir;
  const auto images = dir.path() / "images";
  std::filesystem::create_directories(images);
  for (int i = 0; i < 6; ++i)
    cv::imwrite((images / (std::to_string(i) + ".png")).string(),
                bow::testing::TexturedScene(std::uint64_t(i)));
  const std::string voc = dir.file("orb.hgivoc"), txt = dir.file("orb.txt"),
                    back = dir.file("back.hgivoc");
  std::string out;
  ASSERT_EQ(RunHgiSlam("vocab train --type orb " + images.string() + " --out " + voc + " -k 5 -L 3",
                       &out),
            0)
      << out;
  EXPECT_TRUE(Has(out, "training set: 6 images (of 6 found)")) << out;
  EXPECT_TRUE(Has(out, "trained orb vocabulary: k 5, L 3")) << out;

  ASSERT_EQ(RunHgiSlam("vocab info " + voc + " --json " + dir.file("info.json"), &out), 0) << out;
  EXPECT_TRUE(Has(out, "format:      binary")) << out;
  EXPECT_TRUE(Has(out, "type:        orb")) << out;
  EXPECT_TRUE(Has(out, "k, L:        5, 3")) << out;
  EXPECT_TRUE(Has(out, "weighting:   tf-idf")) << out;
  EXPECT_TRUE(Has(out, "scoring:     l1")) << out;
  EXPECT_TRUE(Has(out, "ORB extractor")) << out;
  EXPECT_TRUE(std::filesystem::exists(dir.file("info.json")));

  ASSERT_EQ(RunHgiSlam("vocab convert " + voc + " " + txt, &out), 0) << out;
  ASSERT_EQ(RunHgiSlam("vocab convert " + txt + " " + back, &out), 0) << out;
  ASSERT_EQ(RunHgiSlam("vocab info " + txt, &out), 0) << out;
  EXPECT_TRUE(Has(out, "format:      dbow2-text")) << out;
  // Binary -> text -> binary keeps the tree and weights (the description says "imported").
  EXPECT_TRUE(bow::LoadVocabulary<bow::BinaryDescriptor256>(voc) ==
              bow::LoadVocabulary<bow::BinaryDescriptor256>(back));
  const std::string a = bow::ReadFileBytes(voc);
  EXPECT_EQ(bow::ReadFileBytes(txt).substr(0, 9), "5 3  0 0\n");

  // A truncated file is refused with a one-line error and exit code 2.
  std::ofstream(dir.file("cut.hgivoc"), std::ios::binary) << a.substr(0, a.size() / 2);
  EXPECT_EQ(RunHgiSlam("vocab info " + dir.file("cut.hgivoc"), &out), 2);
  EXPECT_TRUE(Has(out, "cut.hgivoc: truncated")) << out;
}

TEST(VocabCommand, TrainsFromDescriptorFiles) {
  TempDir dir;
  for (int i = 0; i < 4; ++i)
    bow::WriteDescriptorFile(
        dir.file("d" + std::to_string(i) + ".npy"),
        bow::testing::RandomDescriptors<bow::ByteDescriptor128>(200, std::uint64_t(i)));
  std::string out;
  ASSERT_EQ(RunHgiSlam("vocab train --type salient " + dir.path().string() + " --out " +
                           dir.file("s.txt") + " -k 4 -L 2 --max-descriptors 400",
                       &out),
            0)
      << out;
  EXPECT_TRUE(Has(out, "400 descriptors kept of 800 from descriptor files")) << out;
  ASSERT_EQ(RunHgiSlam("vocab info " + dir.file("s.txt"), &out), 0) << out;
  EXPECT_TRUE(Has(out, "type:        salient")) << out;
}

TEST(VocabCommand, BadInputGivesOneLineErrorsAndExitCode2) {
  TempDir dir;
  std::string out;
  EXPECT_EQ(RunHgiSlam("vocab train --type surf " + dir.path().string() + " --out " + dir.file("v"),
                       &out),
            2);
  EXPECT_TRUE(Has(out, "unknown descriptor type 'surf'")) << out;
  EXPECT_EQ(
      RunHgiSlam("vocab train --type orb " + dir.file("missing") + " --out " + dir.file("v"), &out),
      2);
  EXPECT_TRUE(Has(out, "missing: no such file or folder")) << out;
  std::ofstream(dir.file("junk.txt")) << "hello\n";
  EXPECT_EQ(RunHgiSlam("vocab info " + dir.file("junk.txt"), &out), 2);
  EXPECT_TRUE(Has(out, "not a vocabulary")) << out;
  EXPECT_EQ(
      RunHgiSlam("vocab convert " + dir.file("nothing.hgivoc") + " " + dir.file("x.txt"), &out), 2);
}

}  // namespace
}  // namespace hgi::apps
