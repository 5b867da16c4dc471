#include "hgi/io/tum_source.h"

#include <filesystem>
#include <fstream>

#include "hgi/io/text_table.h"
#include "hgi/util/error.h"

namespace fs = std::filesystem;

namespace hgi::io {

std::optional<geometry::PinholeCamera> TumCamera(int freiburg) {
  // From the TUM RGB-D benchmark's camera calibration page (ROS default for freiburg3).
  geometry::PinholeCamera c;
  c.width = 640;
  c.height = 480;
  switch (freiburg) {
    case 1:
      c.fx = 517.306408; c.fy = 516.469215; c.cx = 318.643040; c.cy = 255.313989;
      c.distortion = geometry::DistortionModel::kRadialTangential;
      c.coeffs = {0.262383, -0.953104, -0.005358, 0.002628, 1.163314};
      return c;
    case 2:
      c.fx = 520.908620; c.fy = 521.007327; c.cx = 325.141442; c.cy = 249.701764;
      c.distortion = geometry::DistortionModel::kRadialTangential;
      c.coeffs = {0.231222, -0.784899, -0.003257, -0.000105, 0.917205};
      return c;
    case 3:
      c.fx = 535.4; c.fy = 539.2; c.cx = 320.1; c.cy = 247.6;
      return c;
    default:
      return std::nullopt;
  }
}

bool TumSource::Matches(const std::string& path) {
  return fs::is_directory(path) && fs::exists(fs::path(path) / "rgb.txt");
}

TumSource::TumSource(const std::string& path, const SourceOptions& options) {
  root_ = path;
  const fs::path root(path);
  const std::string list = (root / "rgb.txt").string();
  if (!fs::exists(list)) throw InputError(path, "no rgb.txt (TUM layout)");
  ReadTextTable(list, 1);  // validates the timestamps with line numbers
  std::ifstream in(list);
  std::string line;
  while (std::getline(in, line)) {
    const auto fields = SplitFields(line);
    if (fields.size() < 2 || fields[0][0] == '#') continue;
    times_.push_back(std::stod(fields[0]));
    files_.push_back((root / fields[1]).string());
  }
  const std::string name = fs::absolute(root).lexically_normal().filename().string();
  for (int k = 1; k <= 3; ++k)
    if (name.find("freiburg" + std::to_string(k)) != std::string::npos) camera_ = TumCamera(k);
  finishSetup();
  std::string gt = options.ground_truth_path;
  if (gt.empty() && fs::exists(root / "groundtruth.txt")) gt = (root / "groundtruth.txt").string();
  if (!gt.empty()) attachGroundTruthByTime(ReadTrajectory(gt), gt, options.max_ground_truth_gap);
}

}  // namespace hgi::io
