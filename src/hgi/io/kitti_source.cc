#include "hgi/io/kitti_source.h"

#include <algorithm>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "hgi/io/kitti_calib.h"
#include "hgi/util/error.h"

namespace fs = std::filesystem;

namespace hgi::io {

namespace {
fs::path ImageDir(const fs::path& root) {
  for (const char* name : {"image_0", "image_2"})
    if (fs::is_directory(root / name)) return root / name;
  return {};
}

std::vector<std::string> ListImages(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg")) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}
}  // namespace

bool KittiSource::Matches(const std::string& path) {
  return fs::is_directory(path) && !ImageDir(path).empty() &&
         (fs::exists(fs::path(path) / "times.txt") || fs::exists(fs::path(path) / "calib.txt"));
}

KittiSource::KittiSource(const std::string& sequence_dir, const SourceOptions& options) {
  root_ = sequence_dir;
  const fs::path root(sequence_dir);
  if (!fs::is_directory(root)) throw InputError(sequence_dir, "sequence folder not found");
  const fs::path images = ImageDir(root);
  if (images.empty()) throw InputError(sequence_dir, "no image_0 (or image_2) folder in the KITTI sequence");
  files_ = ListImages(images);
  if (files_.empty()) throw InputError(images.string(), "no images in folder");

  const std::string times_path = options.times_path.empty() ? (root / "times.txt").string() : options.times_path;
  if (fs::exists(times_path)) {
    times_ = ReadTimes(times_path);
    if (times_.size() != files_.size())
      throw InputError(times_path, std::to_string(times_.size()) + " timestamps for " +
                                       std::to_string(files_.size()) + " images in " + images.string());
  } else {
    spdlog::warn("{}: no times.txt, assuming {} Hz", sequence_dir, kKittiFps);
    for (std::size_t i = 0; i < files_.size(); ++i) times_.push_back(static_cast<double>(i) / kKittiFps);
  }

  const fs::path calib = root / "calib.txt";
  if (fs::exists(calib)) camera_ = ReadKittiCalibration(calib.string()).leftCamera();

  std::string gt = options.ground_truth_path;
  if (gt.empty()) {
    const std::string name = fs::absolute(root).lexically_normal().filename().string();
    for (const fs::path& candidate : {root.parent_path().parent_path() / "poses" / (name + ".txt"),
                                      fs::absolute(root).lexically_normal().parent_path().parent_path() / "poses" /
                                          (name + ".txt"),
                                      root / "poses.txt", root / "poses" / (name + ".txt")}) {
      if (fs::exists(candidate)) {
        gt = candidate.string();
        break;
      }
    }
  }
  finishSetup();
  if (!gt.empty()) {
    const Trajectory traj = ReadTrajectory(gt);
    if (traj.has_timestamps) attachGroundTruthByTime(traj, gt, options.max_ground_truth_gap);
    else attachGroundTruthByIndex(traj, gt);
  }
}

}  // namespace hgi::io
