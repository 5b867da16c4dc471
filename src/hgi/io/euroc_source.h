#pragma once
// EuRoC / ASL layout: mav0/cam0/{data.csv, data/*.png, sensor.yaml}. The path may name the
// dataset folder, mav0 or mav0/cam0. Ground truth: mav0/state_groundtruth_estimate0/data.csv
// (body poses, turned into camera poses with T_BS), a TUM file beside mav0, or --gt.

#include "hgi/io/image_sequence_source.h"

namespace hgi::io {

class EurocSource : public ImageSequenceSource {
 public:
  EurocSource(const std::string& path, const SourceOptions& options);
  Layout layout() const override { return Layout::kEuroc; }
  static bool Matches(const std::string& path);
  /// Body-to-camera extrinsics T_BS from sensor.yaml.
  const geometry::SE3& bodyToCamera() const { return T_BS_; }

 private:
  geometry::SE3 T_BS_;
};

}  // namespace hgi::io
