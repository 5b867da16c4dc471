#include "hgi/io/image_sequence_source.h"

#include <algorithm>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hgi/util/error.h"

namespace hgi::io {

cv::Size FrameSource::imageSize() {
  if (size() == 0) return {};
  return read(0).image.size();
}

cv::Mat ReadGrayImage(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "image file not found");
  cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty()) throw InputError(path, "cannot decode image (corrupt or unsupported format)");
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 256.0);
  if (img.depth() != CV_8U) throw InputError(path, "unsupported pixel type (expected 8 or 16 bit)");
  if (img.channels() == 3) cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
  else if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2GRAY);
  return img;
}

Frame ImageSequenceSource::read(std::size_t i) {
  if (i >= files_.size()) throw InputError(root_, "frame " + std::to_string(i) + " out of range");
  Frame f;
  f.index = i;
  f.timestamp = times_[i];
  f.path = files_[i];
  f.image = ReadGrayImage(files_[i]);
  if (size_.empty()) {
    size_ = f.image.size();
    if (camera_ && camera_->width > 0 && (camera_->width != size_.width || camera_->height != size_.height))
      throw InputError(files_[i], "image is " + std::to_string(size_.width) + "x" + std::to_string(size_.height) +
                                      " but the calibration says " + std::to_string(camera_->width) + "x" +
                                      std::to_string(camera_->height));
    if (camera_ && camera_->width == 0) {
      camera_->width = size_.width;
      camera_->height = size_.height;
    }
  } else if (f.image.size() != size_) {
    throw InputError(files_[i], "image is " + std::to_string(f.image.cols) + "x" + std::to_string(f.image.rows) +
                                    ", the sequence's images are " + std::to_string(size_.width) + "x" +
                                    std::to_string(size_.height));
  }
  if (i < gt_by_frame_.size()) f.ground_truth = gt_by_frame_[i];
  return f;
}

void ImageSequenceSource::finishSetup() {
  if (files_.empty()) throw InputError(root_, "sequence has no images");
  if (times_.size() != files_.size())
    throw InputError(root_, std::to_string(times_.size()) + " timestamps for " + std::to_string(files_.size()) +
                                " images");
  for (std::size_t i = 1; i < times_.size(); ++i)
    if (!(times_[i] > times_[i - 1]))
      throw InputError(root_, "timestamps are not increasing at frame " + std::to_string(i));
  if (fps_ <= 0) fps_ = rateFromTimestamps();
}

double ImageSequenceSource::rateFromTimestamps() const {
  if (times_.size() < 2) return SourceOptions::kDefaultFolderFps;
  std::vector<double> d;
  for (std::size_t i = 1; i < times_.size(); ++i) d.push_back(times_[i] - times_[i - 1]);
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  const double dt = d[d.size() / 2];
  return dt > 0 ? 1.0 / dt : SourceOptions::kDefaultFolderFps;
}

void ImageSequenceSource::attachGroundTruthByIndex(const Trajectory& gt, const std::string& gt_path) {
  if (gt.size() != files_.size())
    throw InputError(gt_path, "mismatched trajectory lengths: " + std::to_string(gt.size()) + " poses for " +
                                  std::to_string(files_.size()) + " images");
  gt_path_ = gt_path;
  gt_ = gt;
  gt_frames_.clear();
  gt_by_frame_.assign(files_.size(), std::nullopt);
  for (std::size_t i = 0; i < gt_.size(); ++i) {
    gt_.poses[i].timestamp = times_[i];
    gt_frames_.push_back(i);
    gt_by_frame_[i] = gt_.poses[i].pose;
  }
  gt_.has_timestamps = true;
}

std::optional<geometry::SE3> InterpolatePose(const Trajectory& traj, double t, double max_gap) {
  const auto& p = traj.poses;
  if (p.empty()) return std::nullopt;
  auto it = std::lower_bound(p.begin(), p.end(), t, [](const StampedPose& s, double v) { return s.timestamp < v; });
  if (it != p.end() && std::abs(it->timestamp - t) < 1e-9) return it->pose;
  if (it == p.begin() || it == p.end()) return std::nullopt;
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  if (b.timestamp - a.timestamp > max_gap) return std::nullopt;
  const double u = (t - a.timestamp) / (b.timestamp - a.timestamp);
  return geometry::SE3(a.pose.rotation().slerp(u, b.pose.rotation()),
                       (1 - u) * a.pose.translation() + u * b.pose.translation());
}

void ImageSequenceSource::attachGroundTruthByTime(const Trajectory& gt, const std::string& gt_path, double max_gap,
                                                  const geometry::SE3& T_body_camera) {
  Trajectory sorted = gt;
  std::sort(sorted.poses.begin(), sorted.poses.end(),
            [](const StampedPose& a, const StampedPose& b) { return a.timestamp < b.timestamp; });
  gt_path_ = gt_path;
  gt_ = Trajectory();
  gt_frames_.clear();
  gt_by_frame_.assign(files_.size(), std::nullopt);
  for (std::size_t i = 0; i < files_.size(); ++i) {
    const auto pose = InterpolatePose(sorted, times_[i], max_gap);
    if (!pose) continue;
    const geometry::SE3 T_wc = *pose * T_body_camera;
    gt_.poses.push_back({times_[i], T_wc});
    gt_frames_.push_back(i);
    gt_by_frame_[i] = T_wc;
  }
  if (gt_.empty())
    throw InputError(gt_path, "no overlapping timestamps between the ground truth and the images");
}

}  // namespace hgi::io
