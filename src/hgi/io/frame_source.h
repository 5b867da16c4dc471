#pragma once
// Frame sources: one interface over the dataset layouts (KITTI odometry, EuRoC/ASL, TUM,
// a folder of images, a video file). A source yields index, timestamp, gray image and, when
// the dataset has it, the ground-truth camera-to-world pose at that frame.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/geometry/camera.h"
#include "hgi/io/trajectory.h"

namespace hgi::io {

struct Frame {
  std::size_t index = 0;
  double timestamp = 0;  ///< seconds
  cv::Mat image;         ///< 8-bit gray, as stored (distorted)
  std::optional<geometry::SE3> ground_truth;
  std::string path;      ///< image file, or the video file
};

enum class Layout { kAuto, kKitti, kEuroc, kTum, kFolder, kVideo };
Layout ParseLayout(const std::string& name);  // auto, kitti, euroc, tum, folder, video
std::string ToString(Layout layout);

struct SourceOptions {
  Layout layout = Layout::kAuto;
  std::string ground_truth_path;  ///< explicit ground-truth file (any trajectory format)
  std::string times_path;         ///< KITTI times.txt when not beside the images
  double fps = 0;                 ///< folder source (and fallback for video); 0 = default
  /// Folder sources without a rate use this, the KITTI rate (10 Hz).
  static constexpr double kDefaultFolderFps = 10.0;
  /// Ground truth is matched to frames within this time (s); EuRoC/TUM ground truth is
  /// interpolated between samples no further apart than this gap.
  double max_ground_truth_gap = 0.1;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual Layout layout() const = 0;
  /// Root path of the sequence as given.
  virtual const std::string& path() const = 0;
  virtual std::size_t size() const = 0;
  /// Reads frame i (0-based). Throws InputError for unreadable or corrupt images and for an
  /// image whose size differs from the sequence's.
  virtual Frame read(std::size_t i) = 0;
  virtual double timestamp(std::size_t i) const = 0;
  /// Calibration found with the sequence (KITTI calib.txt, EuRoC sensor.yaml, TUM folder
  /// name); nullopt when the layout has none (folder, video).
  virtual std::optional<geometry::PinholeCamera> camera() const = 0;
  /// Nominal frame rate in Hz.
  virtual double fps() const = 0;
  /// Ground truth at the frames' timestamps (camera-to-world), when known; its i-th entry is
  /// frame ground_truth_frames()[i].
  virtual const Trajectory& groundTruth() const = 0;
  virtual const std::vector<std::size_t>& groundTruthFrames() const = 0;
  virtual std::string groundTruthPath() const = 0;
  /// Image size of the sequence (from the first frame).
  cv::Size imageSize();
};

/// Detects the layout from the path (or uses options.layout) and opens the sequence.
/// Throws InputError with a line naming the path and the problem.
std::unique_ptr<FrameSource> OpenFrameSource(const std::string& path, const SourceOptions& options = {});
/// The layout OpenFrameSource would pick; throws when none fits.
Layout DetectLayout(const std::string& path);

}  // namespace hgi::io
