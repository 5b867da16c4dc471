#include "hgi/io/kitti_calib.h"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "hgi/io/text_table.h"
#include "hgi/util/error.h"

namespace hgi::io {

geometry::PinholeCamera KittiCalibration::leftCamera() const {
  geometry::PinholeCamera cam;
  cam.fx = P0(0, 0);
  cam.fy = P0(1, 1);
  cam.cx = P0(0, 2);
  cam.cy = P0(1, 2);
  return cam;
}

double KittiCalibration::baseline() const { return has_P1 && P1(0, 0) > 0 ? -P1(0, 3) / P1(0, 0) : 0.0; }

KittiCalibration ReadKittiCalibration(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "calibration file not found");
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open calibration file");
  KittiCalibration calib;
  bool has_P0 = false;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon);
    if (key != "P0" && key != "P1") continue;
    const auto fields = SplitFields(line.substr(colon + 1));
    if (fields.size() != 12)
      throw InputError(path, "line " + std::to_string(number) + ": " + key + " needs 12 numbers, has " +
                                 std::to_string(fields.size()));
    Eigen::Matrix<double, 3, 4> P;
    for (int i = 0; i < 12; ++i) {
      try {
        std::size_t used = 0;
        P(i / 4, i % 4) = std::stod(fields[static_cast<std::size_t>(i)], &used);
        if (used != fields[static_cast<std::size_t>(i)].size()) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        throw InputError(path, "line " + std::to_string(number) + ": '" + fields[static_cast<std::size_t>(i)] +
                                   "' is not a number");
      }
    }
    if (key == "P0") {
      calib.P0 = P;
      has_P0 = true;
    } else {
      calib.P1 = P;
      calib.has_P1 = true;
    }
  }
  if (!has_P0) throw InputError(path, "malformed calibration: no P0 line");
  if (calib.P0(0, 0) <= 0 || calib.P0(1, 1) <= 0 || calib.P0(2, 2) != 1.0)
    throw InputError(path, "malformed calibration: P0 is not a projection matrix with positive focal length");
  return calib;
}

void WriteKittiCalibration(const std::string& path, const geometry::PinholeCamera& cam, double baseline) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot open for writing");
  out << std::scientific << std::setprecision(12);
  auto row = [&](const char* name, double tx) {
    out << name << ": " << cam.fx << ' ' << 0.0 << ' ' << cam.cx << ' ' << tx << ' ' << 0.0 << ' ' << cam.fy << ' '
        << cam.cy << ' ' << 0.0 << ' ' << 0.0 << ' ' << 0.0 << ' ' << 1.0 << ' ' << 0.0 << '\n';
  };
  // KITTI's calib.txt has five lines: the gray pair, the colour pair (same cameras here) and
  // the velodyne transform (identity).
  row("P0", 0.0);
  row("P1", -cam.fx * baseline);
  row("P2", 0.0);
  row("P3", -cam.fx * baseline);
  out << "Tr: 1 0 0 0 0 1 0 0 0 0 1 0\n";
  if (!out) throw InputError(path, "write failed");
}

}  // namespace hgi::io
