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

/// Writes P0 and P1 (stereo partner `baseline` metres to the right, P1[3] = -fx * baseline),
/// P2 = P0 and P3 = P1 (no colour cameras are simulated) and Tr = identity, as KITTI's
/// calib.txt has five lines.
void WriteKittiCalib(const std::string& path, const geometry::PinholeCamera& camera,
                     double baseline);

/// Reads P0 of a KITTI calib.txt. The image size is not in the file: it is taken from the
/// sizes KITTI's cameras have (1241x376, 1242x375, 1226x370, recognised by fx), else left 0.
geometry::PinholeCamera ReadKittiCalib(const std::string& path);

}  // namespace hgi::sim
