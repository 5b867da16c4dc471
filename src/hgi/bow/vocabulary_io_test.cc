#include "hgi/bow/vocabulary_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hgi/bow/bow_test_util.h"
#include "hgi/bow/file_bytes.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::bow {
namespace {

using hgi::testing::TempDir;
using testing::RandomVocabulary;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

template <class Traits>
void ExpectRoundTrips(const Vocabulary<Traits>& v, const TempDir& dir) {
  const std::string bin = dir.file("v.hgivoc"), txt = dir.file("v.txt"),
                    bin2 = dir.file("v2.hgivoc"), txt2 = dir.file("v2.txt");
  SaveVocabulary(v, bin, VocabularyFormat::kBinary);
  const Vocabulary<Traits> from_binary = LoadVocabulary<Traits>(bin);
  EXPECT_TRUE(from_binary == v);
  EXPECT_EQ(from_binary.description(), v.description());
  SaveVocabulary(v, txt, VocabularyFormat::kDbow2Text);
  const Vocabulary<Traits> from_text = LoadVocabulary<Traits>(txt);
  EXPECT_TRUE(from_text == v);  // every weight and float value bit for bit
  // text -> binary -> text gives the same bytes.
  SaveVocabulary(from_text, bin2, VocabularyFormat::kBinary);
  SaveVocabulary(LoadVocabulary<Traits>(bin2), txt2, VocabularyFormat::kDbow2Text);
  EXPECT_EQ(ReadFileBytes(txt), ReadFileBytes(txt2));
}

TEST(VocabularyIo, RoundTripsAreExactForEveryDescriptorType) {
  TempDir dir;
  OrbVocabulary orb = RandomVocabulary<BinaryDescriptor256>(5, 3, 1, true);
  orb.setDescription("test vocabulary");
  ExpectRoundTrips(orb, dir);
  ExpectRoundTrips(
      RandomVocabulary<FloatDescriptor256>(4, 3, 2, true, Scoring::kL2, Weighting::kIdf), dir);
  ExpectRoundTrips(
      RandomVocabulary<ByteDescriptor128>(6, 2, 3, false, Scoring::kL1, Weighting::kBinary), dir);
  ExpectRoundTrips(RandomVocabulary<FloatDescriptor128>(5, 2, 4, true), dir);
  // Cosine is ours: binary only.
  const auto cosine = RandomVocabulary<ByteDescriptor128>(3, 2, 3, false, Scoring::kCosine);
  SaveVocabulary(cosine, dir.file("c.hgivoc"), VocabularyFormat::kBinary);
  EXPECT_TRUE(LoadVocabulary<ByteDescriptor128>(dir.file("c.hgivoc")) == cosine);
  EXPECT_NE(ErrorOf([&] {
              SaveVocabulary(cosine, dir.file("c.txt"), VocabularyFormat::kDbow2Text);
            }).find("no cosine"),
            std::string::npos);
}

// Written as ORB-SLAM2's saveToTextFile writes: "k L  scoring weighting", nodes in id order,
// each descriptor value followed by a space, then one more space and the weight; the file
// ends with a newline, which DBoW2 itself reads as an extra empty line.
std::string OrbSlam2StyleText() {
  std::ostringstream s;
  s << "2 2  0 0\n";
  const auto line = [&](int parent, int leaf, int fill, const char* weight) {
    s << parent << " " << leaf << " ";
    for (int i = 0; i < 32; ++i) s << (fill + i) % 256 << " ";
    s << " " << weight << "\n";
  };
  line(0, 0, 0, "0");    // 1
  line(0, 0, 100, "0");  // 2
  line(1, 1, 10, "0.693147");
  line(1, 1, 20, "1.38629");
  line(2, 1, 110, "2.07944");
  line(2, 1, 120, "1.2e-05");
  return s.str();
}

TEST(VocabularyIo, ImportsOrbSlam2TextAndExportsItByteForByte) {
  TempDir dir;
  const std::string text = OrbSlam2StyleText();
  WriteText(dir.file("ORBvoc.txt"), text);
  const auto kind = PeekVocabularyFile(dir.file("ORBvoc.txt"));
  EXPECT_EQ(kind.format, VocabularyFormat::kDbow2Text);
  EXPECT_EQ(kind.type, DescriptorType::kBinary256);
  const OrbVocabulary v = LoadVocabulary<BinaryDescriptor256>(dir.file("ORBvoc.txt"));
  EXPECT_EQ(v.branching(), 2);
  EXPECT_EQ(v.depth(), 2);
  EXPECT_EQ(v.scoring(), Scoring::kL1);
  EXPECT_EQ(v.weighting(), Weighting::kTfIdf);
  ASSERT_EQ(v.numNodes(), 7u);
  ASSERT_EQ(v.numWords(), 4u);
  EXPECT_EQ(v.nodeOfWord(0), 3u);  // words numbered in line order
  EXPECT_EQ(v.nodeOfWord(3), 6u);
  EXPECT_DOUBLE_EQ(v.wordWeight(0), 0.693147);
  EXPECT_DOUBLE_EQ(v.wordWeight(3), 1.2e-05);
  EXPECT_EQ(v.descriptor(5)[0], 110);
  EXPECT_EQ(v.parent(5), 2u);
  ExportDbow2Text(v, dir.file("out.txt"));
  EXPECT_EQ(ReadFileBytes(dir.file("out.txt")), text);
}

TEST(VocabularyIo, RefusesCorruptAndTruncatedBinaryFiles) {
  TempDir dir;
  const std::string path = dir.file("v.hgivoc");
  SaveVocabulary(RandomVocabulary<BinaryDescriptor256>(4, 3, 5), path, VocabularyFormat::kBinary);
  const std::string good = ReadFileBytes(path);
  const auto load = [&](const std::string& bytes) {
    WriteText(path, bytes);
    return ErrorOf([&] { LoadVocabulary<BinaryDescriptor256>(path); });
  };
  EXPECT_NE(load(good.substr(0, good.size() - 100)).find("truncated"), std::string::npos);
  EXPECT_NE(load(good.substr(0, 20)).find("truncated"), std::string::npos);
  EXPECT_NE(load(good + "x").find("bytes after the end"), std::string::npos);
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x04;
  EXPECT_NE(load(flipped).find("checksum mismatch"), std::string::npos);
  std::string newer = good;
  newer[8] = 9;
  EXPECT_NE(load(newer).find("newer than this build"), std::string::npos);
  std::string bad_count = good;
  bad_count[40] ^= 0x01;  // node count
  EXPECT_NE(load(bad_count).find(path), std::string::npos);
  EXPECT_NE(load("").find("not a vocabulary"), std::string::npos);
  EXPECT_NE(load("hello world\n").find("not a vocabulary"), std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              LoadVocabulary<BinaryDescriptor256>(dir.file("missing.hgivoc"));
            }).find("cannot open"),
            std::string::npos);
}

TEST(VocabularyIo, RefusesAVocabularyOfAnotherDescriptorType) {
  TempDir dir;
  SaveVocabulary(RandomVocabulary<FloatDescriptor256>(3, 2, 5), dir.file("sp.hgivoc"),
                 VocabularyFormat::kBinary);
  SaveVocabulary(RandomVocabulary<ByteDescriptor128>(3, 2, 5), dir.file("sal.txt"),
                 VocabularyFormat::kDbow2Text);
  EXPECT_NE(ErrorOf([&] {
              LoadVocabulary<BinaryDescriptor256>(dir.file("sp.hgivoc"));
            }).find("holds a superpoint vocabulary, not the orb vocabulary expected"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              LoadVocabulary<FloatDescriptor256>(dir.file("sal.txt"));
            }).find("holds a salient"),
            std::string::npos);
  EXPECT_EQ(TypeOf(LoadAnyVocabulary(dir.file("sal.txt"))), DescriptorType::kUint8x128);
  EXPECT_EQ(TypeOf(LoadAnyVocabulary(dir.file("sp.hgivoc"))), DescriptorType::kFloat256);
  // Salient and SIFT text lines have the same length; the values tell them apart.
  SaveVocabulary(RandomVocabulary<FloatDescriptor128>(3, 2, 5), dir.file("sift.txt"),
                 VocabularyFormat::kDbow2Text);
  EXPECT_EQ(PeekVocabularyFile(dir.file("sift.txt")).type, DescriptorType::kFloat128);
  EXPECT_EQ(PeekVocabularyFile(dir.file("sal.txt")).type, DescriptorType::kUint8x128);
}

TEST(VocabularyIo, RefusesMalformedTextWithTheLineNumber) {
  TempDir dir;
  const std::string path = dir.file("bad.txt");
  const std::string good = OrbSlam2StyleText();
  const auto load = [&](const std::string& text) {
    WriteText(path, text);
    return ErrorOf([&] { LoadVocabulary<BinaryDescriptor256>(path); });
  };
  const auto lines_of = [&](std::size_t n) {  // the first n lines
    std::size_t pos = 0;
    for (std::size_t i = 0; i < n; ++i) pos = good.find('\n', pos) + 1;
    return good.substr(0, pos);
  };
  EXPECT_NE(load(lines_of(3)).find("not a leaf but has no children"),
            std::string::npos);  // truncated
  EXPECT_NE(load(lines_of(1)).find("truncated"), std::string::npos);
  std::string bad_value = good;
  bad_value.replace(bad_value.find("\n1 1 10 11 "), 11, "\n1 1 10 x1 ");
  EXPECT_NE(load(bad_value).find("line 4: descriptor value 2"), std::string::npos);
  std::string big_value = good;
  big_value.replace(big_value.find("\n1 1 10 11 "), 11, "\n1 1 10 300 ");
  EXPECT_NE(load(big_value).find("line 4"), std::string::npos);
  EXPECT_NE(load(good + "9 1 1 2 3\n").find("line 8: expected 35 numbers"), std::string::npos);
  std::string forward = good;
  forward.replace(forward.find("\n1 1 "), 5, "\n7 1 ");
  EXPECT_NE(load(forward).find("line 4: parent id"), std::string::npos);
  std::string child_of_leaf = good + "3 1 ";
  for (int i = 0; i < 32; ++i) child_of_leaf += "0 ";
  child_of_leaf += " 1\n";
  EXPECT_NE(load(child_of_leaf).find("parent 3 is marked as a leaf"), std::string::npos);
  EXPECT_NE(load("10 6 3 0\n" + good.substr(good.find('\n') + 1))
                .find("scoring 3 (KL divergence) is not supported"),
            std::string::npos);
  EXPECT_NE(load("10 6 0\n").find("not a vocabulary"), std::string::npos);
}

}  // namespace
}  // namespace hgi::bow
