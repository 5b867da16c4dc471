#include "hgi/sim/kitti_layout.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "hgi/io/kitti_calib.h"

namespace hgi::sim {

namespace {
struct KnownKittiCamera {
  double fx;
  int width, height;
};
// KITTI odometry gray cameras: sequences 00-02, 03, 04-10.
constexpr KnownKittiCamera kKittiCameras[] = {
    {718.856, 1241, 376}, {721.5377, 1242, 375}, {707.0912, 1226, 370}};
constexpr double kFxTolerance = 1e-3;
}  // namespace

KittiPaths MakeKittiPaths(const std::string& root, const std::string& sequence) {
  const std::filesystem::path r(root);
  KittiPaths p;
  p.sequence_dir = (r / "sequences" / sequence).string();
  p.image_dir = (r / "sequences" / sequence / "image_0").string();
  p.times = (r / "sequences" / sequence / "times.txt").string();
  p.calib = (r / "sequences" / sequence / "calib.txt").string();
  p.poses = (r / "poses" / (sequence + ".txt")).string();
  return p;
}

std::string KittiImageName(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06zu.png", index);
  return name;
}

geometry::PinholeCamera ReadKittiCalib(const std::string& path) {
  geometry::PinholeCamera cam = io::ReadKittiCalibration(path).leftCamera();
  for (const auto& known : kKittiCameras)
    if (std::abs(known.fx - cam.fx) < kFxTolerance) {
      cam.width = known.width;
      cam.height = known.height;
    }
  return cam;
}

}  // namespace hgi::sim
