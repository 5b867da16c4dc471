#include "hgi/sim/kitti_layout.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "hgi/util/error.h"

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
constexpr int kProjectionValues = 12;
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

void WriteKittiCalib(const std::string& path, const geometry::PinholeCamera& c, double baseline) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot open for writing");
  const auto line = [&](const char* name, const std::vector<double>& v) {
    out << name << ':';
    char buf[32];
    for (double x : v) {
      std::snprintf(buf, sizeof(buf), " %.12e", x);
      out << buf;
    }
    out << '\n';
  };
  const std::vector<double> p0{c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  std::vector<double> p1 = p0;
  p1[3] = -c.fx * baseline;
  line("P0", p0);
  line("P1", p1);
  line("P2", p0);
  line("P3", p1);
  line("Tr", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0});
  out.flush();
  if (!out) throw InputError(path, "write failed");
}

geometry::PinholeCamera ReadKittiCalib(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open calibration file");
  std::string text;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("P0:", 0) != 0) continue;
    std::istringstream values(line.substr(3));
    std::vector<double> p;
    for (double v; values >> v;) p.push_back(v);
    if (p.size() != kProjectionValues)
      throw InputError(path, "P0 has " + std::to_string(p.size()) + " values, expected 12");
    geometry::PinholeCamera cam;
    cam.fx = p[0];
    cam.cx = p[2];
    cam.fy = p[5];
    cam.cy = p[6];
    if (cam.fx <= 0 || cam.fy <= 0) throw InputError(path, "P0 has a non-positive focal length");
    for (const auto& known : kKittiCameras)
      if (std::abs(known.fx - cam.fx) < kFxTolerance) {
        cam.width = known.width;
        cam.height = known.height;
      }
    return cam;
  }
  throw InputError(path, "no P0 line (expected KITTI calib.txt)");
}

}  // namespace hgi::sim
