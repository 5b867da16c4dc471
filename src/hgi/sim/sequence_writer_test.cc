#include "hgi/sim/sequence_writer.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "hgi/io/frame_source.h"
#include "hgi/io/trajectory.h"
#include "hgi/sim/shapes.h"
#include "hgi/sim/source.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::sim {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kFrames = 12;

Simulator MakeSim(std::uint64_t seed) {
  ShapeSettings shape;
  shape.block_length = 80;
  shape.block_width = 50;
  SimSettings s;
  s.seed = seed;
  s.textures.facade_max_size = 256;
  return Simulator(MakeShapeTrajectory(shape), KittiDefaultCamera().scaled(0.25), s);
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

SequenceWriteResult Write(const Simulator& sim, const std::string& root, int threads) {
  SequenceWriteOptions o;
  o.root = root;
  o.sequence = "07";
  o.frames = kFrames;
  o.threads = threads;
  o.progress = false;
  return WriteKittiSequence(sim, o);
}

TEST(SequenceWriter, WritesTheKittiLayout) {
  testing::TempDir dir;
  const Simulator sim = MakeSim(1);
  const SequenceWriteResult r = Write(sim, dir.path().string(), 2);
  EXPECT_EQ(r.frames, kFrames);
  const fs::path seq = dir.path() / "sequences" / "07";
  for (std::size_t i = 0; i < kFrames; ++i) {
    const cv::Mat img =
        cv::imread((seq / "image_0" / KittiImageName(i)).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty()) << i;
    EXPECT_EQ(img.type(), CV_8UC1);
    EXPECT_EQ(img.cols, sim.camera().width);
    EXPECT_EQ(img.rows, sim.camera().height);
  }
  EXPECT_FALSE(fs::exists(seq / "image_0" / KittiImageName(kFrames)));

  // Poses, times and calibration read back with the project's own readers.
  const io::Trajectory poses = io::ReadKittiPoses((dir.path() / "poses" / "07.txt").string());
  ASSERT_EQ(poses.size(), kFrames);
  for (std::size_t i = 0; i < kFrames; ++i) {
    const auto& truth = sim.groundTruth().poses[i].pose;
    EXPECT_LT((poses.poses[i].pose.translation() - truth.translation()).norm(), 1e-6);
    EXPECT_LT((poses.poses[i].pose.rotation().inverse() * truth.rotation()).vec().norm(), 1e-6);
  }
  const std::vector<double> times = io::ReadTimes((seq / "times.txt").string());
  ASSERT_EQ(times.size(), kFrames);
  EXPECT_NEAR(times[5], sim.groundTruth().poses[5].timestamp, 1e-6);
  const geometry::PinholeCamera cam = ReadKittiCalib((seq / "calib.txt").string());
  EXPECT_NEAR(cam.fx, sim.camera().fx, 1e-6);
  EXPECT_NEAR(cam.fy, sim.camera().fy, 1e-6);
  EXPECT_NEAR(cam.cx, sim.camera().cx, 1e-6);
  EXPECT_NEAR(cam.cy, sim.camera().cy, 1e-6);
  std::ifstream calib((seq / "calib.txt").string());
  std::string p0, p1;
  std::getline(calib, p0);
  std::getline(calib, p1);
  std::istringstream p1_values(p1.substr(3));
  double v[4];
  for (double& x : v) p1_values >> x;
  EXPECT_NEAR(v[3], -sim.camera().fx * 0.54, 1e-6);  // KITTI's stereo baseline
}

TEST(SequenceWriter, WrittenLayoutOpensAsKittiSequence) {
  testing::TempDir dir;
  const Simulator sim = MakeSim(1);
  Write(sim, dir.path().string(), 2);
  const fs::path seq = dir.path() / "sequences" / "07";
  EXPECT_EQ(io::DetectLayout(seq.string()), io::Layout::kKitti);
  auto source = io::OpenFrameSource(seq.string());
  ASSERT_EQ(source->size(), kFrames);
  ASSERT_TRUE(source->camera());
  EXPECT_NEAR(source->camera()->fx, sim.camera().fx, 1e-6);
  // Ground truth is found beside the dataset (poses/07.txt) and matches the rendered poses.
  ASSERT_EQ(source->groundTruth().size(), kFrames);
  const io::Frame f = source->read(kFrames - 1);
  EXPECT_EQ(f.image.cols, sim.camera().width);
  ASSERT_TRUE(f.ground_truth);
  EXPECT_LT((f.ground_truth->translation() - sim.groundTruth().poses[kFrames - 1].pose.translation()).norm(), 1e-6);
  EXPECT_NEAR(f.timestamp, sim.groundTruth().poses[kFrames - 1].timestamp, 1e-6);
}

TEST(SequenceWriter, SameArgumentsGiveByteIdenticalFiles) {
  testing::TempDir a, b, c;
  Write(MakeSim(1), a.path().string(), 2);
  Write(MakeSim(1), b.path().string(), 1);  // another thread count, another order
  Write(MakeSim(2), c.path().string(), 2);
  int differing_seed = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a.path())) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a.path());
    ASSERT_TRUE(fs::exists(b.path() / rel)) << rel;
    EXPECT_EQ(ReadBytes(entry.path().string()), ReadBytes((b.path() / rel).string())) << rel;
    if (rel.extension() == ".png")
      differing_seed += ReadBytes(entry.path().string()) != ReadBytes((c.path() / rel).string());
  }
  EXPECT_EQ(differing_seed, static_cast<int>(kFrames));
}

TEST(SequenceWriter, UnwritableOutputIsAnInputError) {
  testing::TempDir dir;
  std::ofstream(dir.file("file")) << "x";
  SequenceWriteOptions o;
  o.root = dir.file("file");  // a file where the folder should go
  o.progress = false;
  EXPECT_THROW(WriteKittiSequence(MakeSim(1), o), InputError);
}

TEST(KittiLayout, ReadsKittiCalibrationWithItsImageSize) {
  HGI_REQUIRE_DATA(calib, "kitti/calib/05.txt");
  const geometry::PinholeCamera cam = ReadKittiCalib(calib);
  EXPECT_EQ(cam.width, 1226);
  EXPECT_EQ(cam.height, 370);
  EXPECT_NEAR(cam.fx, 707.0912, 1e-9);
}

}  // namespace
}  // namespace hgi::sim
