#include "hgi/io/euroc_source.h"

#include <filesystem>
#include <fstream>

#include <opencv2/core/persistence.hpp>

#include "hgi/io/text_table.h"
#include "hgi/util/error.h"

namespace fs = std::filesystem;

namespace hgi::io {

namespace {
// Resolves the path to the cam0 folder (holding data.csv) if the layout fits.
fs::path FindCam0(const fs::path& p) {
  for (const fs::path& c : {p / "mav0" / "cam0", p / "cam0", p})
    if (fs::exists(c / "data.csv") && fs::is_directory(c / "data")) return c;
  return {};
}

struct SensorYaml {
  geometry::PinholeCamera camera;
  geometry::SE3 T_BS;
  double rate = 0;
};

std::vector<double> Numbers(const cv::FileNode& node) {
  std::vector<double> v;
  if (node.isSeq())
    for (auto it = node.begin(); it != node.end(); ++it) v.push_back(static_cast<double>(*it));
  return v;
}

SensorYaml ReadSensorYaml(const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML))
      throw InputError(path, "cannot parse sensor.yaml");
  } catch (const cv::Exception& e) {
    throw InputError(path, "malformed sensor.yaml: " + std::string(e.err));
  }
  SensorYaml s;
  const auto intr = Numbers(fs["intrinsics"]);
  if (intr.size() != 4) throw InputError(path, "malformed calibration: 'intrinsics' must hold fu, fv, cu, cv");
  s.camera.fx = intr[0];
  s.camera.fy = intr[1];
  s.camera.cx = intr[2];
  s.camera.cy = intr[3];
  const auto res = Numbers(fs["resolution"]);
  if (res.size() == 2) {
    s.camera.width = static_cast<int>(res[0]);
    s.camera.height = static_cast<int>(res[1]);
  }
  const std::string model = fs["distortion_model"].empty() ? "" : static_cast<std::string>(fs["distortion_model"]);
  const auto d = Numbers(fs["distortion_coefficients"]);
  if (model == "radial-tangential" || model == "radtan") {
    if (d.size() < 4) throw InputError(path, "malformed calibration: radial-tangential needs 4 coefficients");
    s.camera.distortion = geometry::DistortionModel::kRadialTangential;
    s.camera.coeffs = {d[0], d[1], d[2], d[3], d.size() > 4 ? d[4] : 0.0};
  } else if (model == "equidistant") {
    if (d.size() < 4) throw InputError(path, "malformed calibration: equidistant needs 4 coefficients");
    s.camera.distortion = geometry::DistortionModel::kEquidistant;
    s.camera.coeffs = {d[0], d[1], d[2], d[3], 0.0};
  } else if (!model.empty() && model != "none") {
    throw InputError(path, "distortion model '" + model + "' is not supported");
  }
  const cv::FileNode tbs = fs["T_BS"];
  if (!tbs.empty()) {
    const auto m = Numbers(tbs["data"]);
    if (m.size() != 16) throw InputError(path, "malformed calibration: T_BS needs 16 values");
    Eigen::Matrix4d T;
    for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = m[static_cast<std::size_t>(i)];
    s.T_BS = geometry::SE3::FromMatrix(T);
  }
  if (!fs["rate_hz"].empty()) s.rate = static_cast<double>(fs["rate_hz"]);
  if (s.camera.fx <= 0 || s.camera.fy <= 0) throw InputError(path, "malformed calibration: non-positive focal length");
  return s;
}
}  // namespace

bool EurocSource::Matches(const std::string& path) { return fs::is_directory(path) && !FindCam0(path).empty(); }

EurocSource::EurocSource(const std::string& path, const SourceOptions& options) {
  root_ = path;
  if (!fs::is_directory(path)) throw InputError(path, "sequence folder not found");
  const fs::path cam0 = FindCam0(path);
  if (cam0.empty()) throw InputError(path, "no mav0/cam0/data.csv with a data folder (EuRoC layout)");
  const std::string csv = (cam0 / "data.csv").string();
  const TextTable table = ReadTextTable(csv, 1);
  if (table.rows.empty()) throw InputError(csv, "no frames listed");
  {
    // File names are the second column; read the raw lines again for them.
    std::ifstream in(csv);
    std::string line;
    while (std::getline(in, line)) {
      const auto fields = SplitFields(line);
      if (fields.size() < 2 || fields[0].empty() || fields[0][0] == '#') continue;
      times_.push_back(std::stod(fields[0]) * 1e-9);
      files_.push_back((cam0 / "data" / fields[1]).string());
    }
  }
  const fs::path sensor = cam0 / "sensor.yaml";
  if (fs::exists(sensor)) {
    const SensorYaml s = ReadSensorYaml(sensor.string());
    camera_ = s.camera;
    T_BS_ = s.T_BS;
    fps_ = s.rate;
  }
  finishSetup();

  std::string gt = options.ground_truth_path;
  const fs::path mav0 = cam0.parent_path();
  if (gt.empty()) {
    for (const fs::path& c : {mav0 / "state_groundtruth_estimate0" / "data.csv", mav0.parent_path() / "groundtruth_tum.txt",
                              mav0.parent_path() / "groundtruth.txt", mav0.parent_path() / "groundtruth.csv"})
      if (fs::exists(c)) {
        gt = c.string();
        break;
      }
  }
  if (!gt.empty()) attachGroundTruthByTime(ReadTrajectory(gt), gt, options.max_ground_truth_gap, T_BS_);
}

}  // namespace hgi::io
