#pragma once
// KITTI odometry layout: sequences/NN/{image_0/%06d.png, times.txt, calib.txt}; ground truth
// poses/NN.txt found beside the dataset (../../poses/NN.txt) or given explicitly.

#include "hgi/io/image_sequence_source.h"

namespace hgi::io {

class KittiSource : public ImageSequenceSource {
 public:
  KittiSource(const std::string& sequence_dir, const SourceOptions& options);
  Layout layout() const override { return Layout::kKitti; }
  /// True when the folder looks like a KITTI sequence (image_0 or image_2 and times.txt).
  static bool Matches(const std::string& path);
  /// Frame rate of KITTI odometry (10 Hz), used when times.txt is missing.
  static constexpr double kKittiFps = 10.0;
};

}  // namespace hgi::io
