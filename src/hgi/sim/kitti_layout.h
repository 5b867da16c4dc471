#pragma once
// The KITTI odometry layout the simulator writes: sequences/NN/image_0/%06d.png,
// sequences/NN/times.txt, sequences/NN/calib.txt and poses/NN.txt under one root.

#include <string>

#include "hgi/geometry/camera.h"

namespace hgi::sim {

struct KittiPaths {
  std::string sequence_dir, image_dir, times, calib, poses;
};
KittiPaths MakeKittiPaths(const std::string& root, const std::string& sequence);
std::string KittiImageName(std::size_t index);  ///< "000042.png"

/// The left camera of a KITTI calib.txt (io::ReadKittiCalibration). The image size is not in the file: it is taken from the
/// sizes KITTI's cameras have (1241x376, 1242x375, 1226x370, recognised by fx), else left 0.
geometry::PinholeCamera ReadKittiCalib(const std::string& path);

}  // namespace hgi::sim
