#pragma once
// A folder of images (png, jpg, pgm, ...) in name order, with a frame rate; and a video file.

#include <opencv2/videoio.hpp>

#include "hgi/io/image_sequence_source.h"

namespace hgi::io {

class FolderSource : public ImageSequenceSource {
 public:
  FolderSource(const std::string& path, const SourceOptions& options);
  Layout layout() const override { return Layout::kFolder; }
  static bool Matches(const std::string& path);
  static bool IsImageFile(const std::string& path);
};

class VideoSource : public FrameSource {
 public:
  VideoSource(const std::string& path, const SourceOptions& options);
  Layout layout() const override { return Layout::kVideo; }
  const std::string& path() const override { return path_; }
  std::size_t size() const override { return count_; }
  Frame read(std::size_t i) override;
  double timestamp(std::size_t i) const override { return static_cast<double>(i) / fps_; }
  std::optional<geometry::PinholeCamera> camera() const override { return std::nullopt; }
  double fps() const override { return fps_; }
  const Trajectory& groundTruth() const override { return gt_; }
  const std::vector<std::size_t>& groundTruthFrames() const override { return gt_frames_; }
  std::string groundTruthPath() const override { return {}; }
  static bool Matches(const std::string& path);

 private:
  std::string path_;
  cv::VideoCapture capture_;
  std::size_t count_ = 0;
  std::size_t next_ = 0;  ///< index of the frame the capture returns next
  double fps_ = 0;
  Trajectory gt_;
  std::vector<std::size_t> gt_frames_;
};

}  // namespace hgi::io
