#pragma once
// TUM RGB-D / monocular layout: rgb.txt ("timestamp filename" lines) and groundtruth.txt
// (TUM trajectory). Calibration: the published intrinsics of the freiburg1/2/3 cameras when
// the folder name says which; otherwise from a settings file.

#include "hgi/io/image_sequence_source.h"

namespace hgi::io {

class TumSource : public ImageSequenceSource {
 public:
  TumSource(const std::string& path, const SourceOptions& options);
  Layout layout() const override { return Layout::kTum; }
  static bool Matches(const std::string& path);
};

/// Published TUM RGB-D color camera calibrations (freiburg 1, 2, 3), as in ORB-SLAM2's
/// TUM1/2/3.yaml; nullopt for any other number.
std::optional<geometry::PinholeCamera> TumCamera(int freiburg);

}  // namespace hgi::io
