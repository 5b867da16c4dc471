#include "hgi/io/folder_source.h"

#include <algorithm>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "hgi/util/error.h"

namespace fs = std::filesystem;

namespace hgi::io {

namespace {
std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
}  // namespace

bool FolderSource::IsImageFile(const std::string& path) {
  const std::string ext = Lower(fs::path(path).extension().string());
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm" || ext == ".ppm" || ext == ".bmp" ||
         ext == ".tif" || ext == ".tiff";
}

bool FolderSource::Matches(const std::string& path) {
  if (!fs::is_directory(path)) return false;
  for (const auto& e : fs::directory_iterator(path))
    if (e.is_regular_file() && IsImageFile(e.path().string())) return true;
  return false;
}

FolderSource::FolderSource(const std::string& path, const SourceOptions& options) {
  root_ = path;
  if (!fs::is_directory(path)) throw InputError(path, "image folder not found");
  for (const auto& e : fs::directory_iterator(path))
    if (e.is_regular_file() && IsImageFile(e.path().string())) files_.push_back(e.path().string());
  std::sort(files_.begin(), files_.end());
  if (files_.empty()) throw InputError(path, "no images in folder");
  fps_ = options.fps > 0 ? options.fps : SourceOptions::kDefaultFolderFps;
  for (std::size_t i = 0; i < files_.size(); ++i) times_.push_back(static_cast<double>(i) / fps_);
  finishSetup();
  if (!options.ground_truth_path.empty()) {
    const Trajectory gt = ReadTrajectory(options.ground_truth_path);
    if (gt.has_timestamps) attachGroundTruthByTime(gt, options.ground_truth_path, options.max_ground_truth_gap);
    else attachGroundTruthByIndex(gt, options.ground_truth_path);
  }
}

bool VideoSource::Matches(const std::string& path) {
  if (!fs::is_regular_file(path)) return false;
  const std::string ext = Lower(fs::path(path).extension().string());
  return ext == ".mp4" || ext == ".avi" || ext == ".mkv" || ext == ".mov" || ext == ".webm" || ext == ".mpg" ||
         ext == ".mpeg" || ext == ".m4v";
}

VideoSource::VideoSource(const std::string& path, const SourceOptions& options) : path_(path) {
  if (!fs::exists(path)) throw InputError(path, "video file not found");
  if (!capture_.open(path)) throw InputError(path, "cannot open video (corrupt or unsupported codec)");
  const double n = capture_.get(cv::CAP_PROP_FRAME_COUNT);
  count_ = n > 0 ? static_cast<std::size_t>(n) : 0;
  if (count_ == 0) throw InputError(path, "video has no frames");
  const double container_fps = capture_.get(cv::CAP_PROP_FPS);
  fps_ = options.fps > 0 ? options.fps : (container_fps > 0 ? container_fps : SourceOptions::kDefaultFolderFps);
}

Frame VideoSource::read(std::size_t i) {
  if (i >= count_) throw InputError(path_, "frame " + std::to_string(i) + " out of range");
  if (i != next_) capture_.set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(i));
  cv::Mat bgr;
  if (!capture_.read(bgr) || bgr.empty()) throw InputError(path_, "cannot decode frame " + std::to_string(i));
  next_ = i + 1;
  Frame f;
  f.index = i;
  f.timestamp = timestamp(i);
  f.path = path_;
  if (bgr.channels() == 3) cv::cvtColor(bgr, f.image, cv::COLOR_BGR2GRAY);
  else f.image = bgr;
  return f;
}

}  // namespace hgi::io
