#pragma once
// Where a simulated sequence's trajectory and camera come from: a ground-truth file (KITTI
// poses with optional times, TUM, EuRoC) or a built-in shape; the KITTI 00-02 camera unless a
// calibration is given.

#include <string>

#include "hgi/geometry/camera.h"
#include "hgi/io/trajectory.h"

namespace hgi::sim {

/// KITTI odometry sequences 00-02, left gray camera (P0), full resolution 1241x376.
geometry::PinholeCamera KittiDefaultCamera();

/// Reads a trajectory for rendering. KITTI files get `times_path` (or i / fps when empty);
/// other formats are re-expressed in their first pose's frame, which the simulator takes as
/// a level camera (y down), as KITTI's world is.
io::Trajectory LoadRenderTrajectory(const std::string& poses_path, const std::string& times_path,
                                    io::TrajectoryFormat format, double fps);

/// "05" for ".../poses/05.txt", else "00".
std::string SequenceNameFor(const std::string& poses_path);

}  // namespace hgi::sim
