#pragma once
// Shared base of the sources backed by one image file per frame: stores the file list and
// timestamps, reads and checks images, attaches ground truth by index or by time.

#include "hgi/io/frame_source.h"

namespace hgi::io {

class ImageSequenceSource : public FrameSource {
 public:
  std::size_t size() const override { return files_.size(); }
  Frame read(std::size_t i) override;
  double timestamp(std::size_t i) const override { return times_.at(i); }
  const std::string& path() const override { return root_; }
  std::optional<geometry::PinholeCamera> camera() const override { return camera_; }
  double fps() const override { return fps_; }
  const Trajectory& groundTruth() const override { return gt_; }
  const std::vector<std::size_t>& groundTruthFrames() const override { return gt_frames_; }
  std::string groundTruthPath() const override { return gt_path_; }

 protected:
  /// Checks the list is non-empty and timestamps are increasing.
  void finishSetup();
  /// Ground truth one pose per frame (KITTI).
  void attachGroundTruthByIndex(const Trajectory& gt, const std::string& gt_path);
  /// Ground truth interpolated at frame timestamps (EuRoC, TUM); T_sensor is applied on the
  /// right (body-to-camera extrinsics) so that poses are camera-to-world.
  void attachGroundTruthByTime(const Trajectory& gt, const std::string& gt_path, double max_gap,
                               const geometry::SE3& T_body_camera = geometry::SE3());
  /// Median frame interval of the timestamps, as a rate.
  double rateFromTimestamps() const;

  std::string root_;
  std::vector<std::string> files_;
  std::vector<double> times_;
  std::optional<geometry::PinholeCamera> camera_;
  double fps_ = 0;
  Trajectory gt_;
  std::vector<std::size_t> gt_frames_;
  std::vector<std::optional<geometry::SE3>> gt_by_frame_;
  std::string gt_path_;
  cv::Size size_;
};

/// Reads an 8-bit gray image; throws InputError for a missing, unreadable or corrupt file.
cv::Mat ReadGrayImage(const std::string& path);
/// Pose at time t by linear/slerp interpolation of a time-sorted trajectory; nullopt outside
/// the span or when the bracketing samples are more than max_gap apart.
std::optional<geometry::SE3> InterpolatePose(const Trajectory& traj, double t, double max_gap);

}  // namespace hgi::io
