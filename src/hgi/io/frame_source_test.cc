#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "hgi/io/euroc_source.h"
#include "hgi/io/frame_source.h"
#include "hgi/io/kitti_calib.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace fs = std::filesystem;

namespace hgi::io {
namespace {

cv::Mat TestImage(int w, int h, int seed) {
  cv::Mat img(h, w, CV_8U);
  cv::RNG rng(static_cast<uint64_t>(seed));
  rng.fill(img, cv::RNG::UNIFORM, 0, 255);
  return img;
}

Trajectory Line(std::size_t n, double t0, double dt) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i)
    t.poses.push_back({t0 + dt * double(i), geometry::SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, double(i)))});
  return t;
}

// dataset/sequences/07/{image_0, times.txt, calib.txt} and dataset/poses/07.txt
fs::path WriteKitti(const fs::path& root, int n, cv::Size size) {
  const fs::path seq = root / "sequences" / "07";
  fs::create_directories(seq / "image_0");
  fs::create_directories(root / "poses");
  std::ofstream times(seq / "times.txt");
  for (int i = 0; i < n; ++i) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    cv::imwrite((seq / "image_0" / name).string(), TestImage(size.width, size.height, i));
    times << 0.1 * i << "\n";
  }
  geometry::PinholeCamera cam;
  cam.fx = cam.fy = 100;
  cam.cx = size.width / 2.0;
  cam.cy = size.height / 2.0;
  WriteKittiCalibration((seq / "calib.txt").string(), cam, 0.54);
  WriteKittiPoses((root / "poses" / "07.txt").string(), Line(static_cast<std::size_t>(n), 0, 0.1));
  return seq;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(KittiSource, ReadsGeneratedSequence) {
  testing::TempDir dir;
  const fs::path seq = WriteKitti(dir.path(), 5, {64, 48});
  EXPECT_EQ(DetectLayout(seq.string()), Layout::kKitti);
  auto src = OpenFrameSource(seq.string() + "/");
  ASSERT_EQ(src->size(), 5u);
  EXPECT_NEAR(src->fps(), 10.0, 1e-9);
  const Frame f = src->read(3);
  EXPECT_EQ(f.image.size(), cv::Size(64, 48));
  EXPECT_EQ(f.image.type(), CV_8U);
  EXPECT_NEAR(f.timestamp, 0.3, 1e-12);
  ASSERT_TRUE(f.ground_truth);
  EXPECT_NEAR(f.ground_truth->translation().z(), 3.0, 1e-9);
  ASSERT_TRUE(src->camera());
  EXPECT_DOUBLE_EQ(src->camera()->fx, 100);
  EXPECT_EQ(src->groundTruth().size(), 5u);
  EXPECT_EQ(cv::norm(f.image, TestImage(64, 48, 3), cv::NORM_INF), 0);
}

TEST(KittiSource, BadInputIsReportedWithTheFile) {
  testing::TempDir dir;
  const fs::path seq = WriteKitti(dir.path(), 4, {64, 48});
  // Corrupt image.
  std::ofstream(seq / "image_0" / "000002.png") << "not a png";
  auto src = OpenFrameSource(seq.string());
  EXPECT_NE(ErrorOf([&] { src->read(2); }).find("000002.png: cannot decode image"), std::string::npos);
  // Wrong size.
  cv::imwrite((seq / "image_0" / "000002.png").string(), TestImage(32, 48, 0));
  src->read(0);
  EXPECT_NE(ErrorOf([&] { src->read(2); }).find("image is 32x48"), std::string::npos);
  // Mismatched ground-truth length.
  WriteKittiPoses((dir.path() / "poses" / "07.txt").string(), Line(3, 0, 0.1));
  EXPECT_NE(ErrorOf([&] { OpenFrameSource(seq.string()); }).find("mismatched trajectory lengths"), std::string::npos);
  WriteKittiPoses((dir.path() / "poses" / "07.txt").string(), Line(4, 0, 0.1));
  // Malformed calibration.
  std::ofstream(seq / "calib.txt") << "P0: 1 2 3\n";
  EXPECT_NE(ErrorOf([&] { OpenFrameSource(seq.string()); }).find("calib.txt: line 1: P0 needs 12 numbers"),
            std::string::npos);
  std::ofstream(seq / "calib.txt") << "P1: 1 0 0 0 0 1 0 0 0 0 1 0\n";
  EXPECT_NE(ErrorOf([&] { OpenFrameSource(seq.string()); }).find("no P0"), std::string::npos);
  // Times that do not match the images.
  std::ofstream(seq / "calib.txt") << "P0: 100 0 32 0 0 100 24 0 0 0 1 0\n";
  std::ofstream(seq / "times.txt") << "0\n0.1\n";
  EXPECT_NE(ErrorOf([&] { OpenFrameSource(seq.string()); }).find("2 timestamps for 4 images"), std::string::npos);
}

TEST(FrameSource, MissingAndEmptyFolders) {
  testing::TempDir dir;
  EXPECT_NE(ErrorOf([&] { OpenFrameSource(dir.file("nope")); }).find("no such file or folder"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { OpenFrameSource(dir.path().string()); }).find("folder is empty"), std::string::npos);
  fs::create_directories(dir.path() / "seq" / "image_0");
  std::ofstream(dir.path() / "seq" / "times.txt") << "0\n";
  EXPECT_NE(ErrorOf([&] { OpenFrameSource((dir.path() / "seq").string()); }).find("no images in folder"),
            std::string::npos);
  std::ofstream(dir.file("notes.txt")) << "x";
  EXPECT_NE(ErrorOf([&] { OpenFrameSource(dir.file("notes.txt")); }).find("not a sequence folder"), std::string::npos);
}

TEST(FolderSource, ImagesInNameOrderWithRate) {
  testing::TempDir dir;
  for (int i : {2, 0, 1}) cv::imwrite(dir.file("img" + std::to_string(i) + ".png"), TestImage(40, 30, i));
  SourceOptions o;
  o.fps = 5;
  auto src = OpenFrameSource(dir.path().string(), o);
  EXPECT_EQ(src->layout(), Layout::kFolder);
  ASSERT_EQ(src->size(), 3u);
  EXPECT_NEAR(src->timestamp(2), 0.4, 1e-12);
  EXPECT_EQ(cv::norm(src->read(1).image, TestImage(40, 30, 1), cv::NORM_INF), 0);
  EXPECT_FALSE(src->camera());
}

TEST(VideoSource, ReadsFramesOfAnAviFile) {
  testing::TempDir dir;
  const std::string path = dir.file("clip.avi");
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 15, cv::Size(64, 48), false);
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 6; ++i) w.write(cv::Mat(48, 64, CV_8U, cv::Scalar(40 * i)));
  }
  auto src = OpenFrameSource(path);
  EXPECT_EQ(src->layout(), Layout::kVideo);
  ASSERT_EQ(src->size(), 6u);
  EXPECT_NEAR(src->fps(), 15, 1e-6);
  EXPECT_NEAR(cv::mean(src->read(4).image)[0], 160, 3);
  EXPECT_NEAR(cv::mean(src->read(1).image)[0], 40, 3);  // seeking back
  std::ofstream(dir.file("broken.mp4")) << "garbage";
  EXPECT_THROW(OpenFrameSource(dir.file("broken.mp4")), InputError);
}

TEST(TumSource, GeneratedSequenceWithInterpolatedGroundTruth) {
  testing::TempDir dir;
  const fs::path root = dir.path() / "rgbd_dataset_freiburg1_xyz";
  fs::create_directories(root / "rgb");
  std::ofstream list(root / "rgb.txt");
  list << "# color images\n# timestamp filename\n";
  for (int i = 0; i < 4; ++i) {
    const double t = 100.0 + i / 30.0;
    const std::string name = "rgb/" + std::to_string(t) + ".png";
    cv::imwrite((root / name).string(), TestImage(640, 480, i));
    list << std::fixed << t << " " << name << "\n";
  }
  list.close();
  WriteTumTrajectory((root / "groundtruth.txt").string(), Line(40, 99.99, 0.01));
  auto src = OpenFrameSource(root.string());
  EXPECT_EQ(src->layout(), Layout::kTum);
  ASSERT_EQ(src->size(), 4u);
  ASSERT_TRUE(src->camera());
  EXPECT_NEAR(src->camera()->fx, 517.306408, 1e-9);  // freiburg1 from the folder name
  const Frame f = src->read(2);
  ASSERT_TRUE(f.ground_truth);
  // z = (t - 99.99) / 0.01 along the line.
  EXPECT_NEAR(f.ground_truth->translation().z(), (f.timestamp - 99.99) / 0.01, 1e-6);
  // No overlap with the images.
  WriteTumTrajectory((root / "groundtruth.txt").string(), Line(10, 5.0, 0.01));
  EXPECT_NE(ErrorOf([&] { OpenFrameSource(root.string()); }).find("no overlapping timestamps"), std::string::npos);
}

TEST(EurocSource, ReadsSharedMicroSequence) {
  HGI_REQUIRE_DATA(root, "euroc_v101_micro");
  auto src = OpenFrameSource(root);
  EXPECT_EQ(src->layout(), Layout::kEuroc);
  ASSERT_EQ(src->size(), 95u);
  EXPECT_NEAR(src->fps(), 20, 1e-9);
  const Frame f = src->read(0);
  EXPECT_EQ(f.image.size(), cv::Size(752, 480));
  EXPECT_NEAR(f.timestamp, 1403715273.262142976, 1e-4);
  const auto cam = src->camera();
  ASSERT_TRUE(cam);
  EXPECT_EQ(cam->distortion, geometry::DistortionModel::kRadialTangential);
  EXPECT_DOUBLE_EQ(cam->fx, 458.654);
  EXPECT_EQ(src->groundTruth().size(), 95u);
  // Camera pose = body pose (TUM file, first line) composed with T_BS.
  const auto& euroc = dynamic_cast<const EurocSource&>(*src);
  const geometry::SE3 T_wb(Eigen::Quaterniond(0.069433, -0.824237, -0.106942, -0.551702),
                           Eigen::Vector3d(0.878895, 2.183400, 0.948427));
  const geometry::SE3 expected = T_wb * euroc.bodyToCamera();
  ASSERT_TRUE(f.ground_truth);
  EXPECT_LT((f.ground_truth->translation() - expected.translation()).norm(), 1e-4);
  EXPECT_NEAR(euroc.bodyToCamera().translation().x(), -0.0216401454975, 1e-12);
}

TEST(EurocSource, GeneratedLayoutWithCsvGroundTruthAndBadYaml) {
  testing::TempDir dir;
  const fs::path cam0 = dir.path() / "MH_01" / "mav0" / "cam0";
  fs::create_directories(cam0 / "data");
  fs::create_directories(dir.path() / "MH_01" / "mav0" / "state_groundtruth_estimate0");
  std::ofstream csv(cam0 / "data.csv");
  csv << "#timestamp [ns],filename\n";
  for (int i = 0; i < 3; ++i) {
    const long long ns = 1000000000LL + 50000000LL * i;
    cv::imwrite((cam0 / "data" / (std::to_string(ns) + ".png")).string(), TestImage(40, 30, i));
    csv << ns << "," << ns << ".png\n";
  }
  csv.close();
  WriteEurocGroundTruth((dir.path() / "MH_01/mav0/state_groundtruth_estimate0/data.csv").string(), Line(30, 0.99, 0.005));
  std::ofstream(cam0 / "sensor.yaml") << "%YAML:1.0\nintrinsics: [100, 100, 20, 15]\nresolution: [40, 30]\n"
                                         "distortion_model: radial-tangential\ndistortion_coefficients: [0, 0, 0, 0]\n"
                                         "rate_hz: 20\n";
  auto src = OpenFrameSource((dir.path() / "MH_01").string());
  ASSERT_EQ(src->size(), 3u);
  ASSERT_TRUE(src->read(1).ground_truth);
  EXPECT_NEAR(src->read(1).ground_truth->translation().z(), (1.05 - 0.99) / 0.005, 1e-3);
  std::ofstream(cam0 / "sensor.yaml") << "%YAML:1.0\nintrinsics: [100, 100]\n";
  EXPECT_NE(ErrorOf([&] { OpenFrameSource((dir.path() / "MH_01").string()); }).find("malformed calibration"),
            std::string::npos);
  std::ofstream(cam0 / "sensor.yaml") << "%YAML:1.0\nintrinsics: [100, 100, 20, 15]\nresolution: [64, 48]\n";
  auto wrong = OpenFrameSource((dir.path() / "MH_01").string());
  EXPECT_NE(ErrorOf([&] { wrong->read(0); }).find("but the calibration says 64x48"), std::string::npos);
}

TEST(KittiCalibration, ReadsSharedCalibration) {
  HGI_REQUIRE_DATA(path, "kitti/calib/00.txt");
  const auto calib = ReadKittiCalibration(path);
  EXPECT_DOUBLE_EQ(calib.leftCamera().fx, 718.856);
  EXPECT_NEAR(calib.baseline(), 0.537, 1e-3);
}

}  // namespace
}  // namespace hgi::io
