#pragma once
// Trajectories and their file formats: KITTI (12 numbers a line, 3x4 row-major T_wc, no
// timestamps), TUM (`t tx ty tz qx qy qz qw`), EuRoC ground-truth CSV (ns, p, q w x y z, ...).
// Conventions follow the evo tool so its numbers can be checked against ours.

#include <optional>
#include <string>
#include <vector>

#include "hgi/geometry/se3.h"

namespace hgi::io {

struct StampedPose {
  double timestamp = 0;     ///< seconds; for KITTI files without times, the line index
  geometry::SE3 pose;       ///< camera (or body) to world
};

struct Trajectory {
  std::vector<StampedPose> poses;
  bool has_timestamps = true;  ///< false for KITTI pose files read without a times file

  std::size_t size() const { return poses.size(); }
  bool empty() const { return poses.empty(); }
  std::vector<double> timestamps() const;
  std::vector<Eigen::Vector3d> positions() const;
  /// Total path length in metres.
  double length() const;
};

enum class TrajectoryFormat { kAuto, kKitti, kTum, kEuroc };

TrajectoryFormat ParseTrajectoryFormat(const std::string& name);  // "auto", "kitti", "tum", "euroc"
std::string ToString(TrajectoryFormat format);

/// Recognises the format from the content: the EuRoC CSV header or 17/8-column comma lines,
/// 12 numbers a line (KITTI), 8 numbers a line (TUM). Throws InputError when none fits.
TrajectoryFormat DetectTrajectoryFormat(const std::string& path);

/// Reads a trajectory; throws InputError naming the file and the problem on bad content.
Trajectory ReadTrajectory(const std::string& path, TrajectoryFormat format = TrajectoryFormat::kAuto);
Trajectory ReadKittiPoses(const std::string& path);
Trajectory ReadTumTrajectory(const std::string& path);
Trajectory ReadEurocGroundTruth(const std::string& path);
/// One timestamp (seconds) a line, as KITTI's times.txt.
std::vector<double> ReadTimes(const std::string& path);
/// Assigns times to a KITTI trajectory read without them; sizes must agree.
void AttachTimes(Trajectory* trajectory, const std::vector<double>& times, const std::string& times_path);

void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory);
void WriteKittiPoses(const std::string& path, const Trajectory& trajectory);
void WriteEurocGroundTruth(const std::string& path, const Trajectory& trajectory);
void WriteTrajectory(const std::string& path, const Trajectory& trajectory, TrajectoryFormat format);

}  // namespace hgi::io
