#include "hgi/sim/source.h"

#include <cctype>
#include <filesystem>

#include "hgi/util/error.h"

namespace hgi::sim {

namespace {
// KITTI calib/00.txt, P0.
constexpr double kKittiFx = 718.856;
constexpr double kKittiCx = 607.1928;
constexpr double kKittiCy = 185.2157;
constexpr int kKittiWidth = 1241;
constexpr int kKittiHeight = 376;
}  // namespace

geometry::PinholeCamera KittiDefaultCamera() {
  geometry::PinholeCamera c;
  c.width = kKittiWidth;
  c.height = kKittiHeight;
  c.fx = c.fy = kKittiFx;
  c.cx = kKittiCx;
  c.cy = kKittiCy;
  return c;
}

io::Trajectory LoadRenderTrajectory(const std::string& poses_path, const std::string& times_path,
                                    io::TrajectoryFormat format, double fps) {
  if (fps <= 0) throw InputError("", "sim: --fps must be positive");
  if (format == io::TrajectoryFormat::kAuto) format = io::DetectTrajectoryFormat(poses_path);
  io::Trajectory t = io::ReadTrajectory(poses_path, format);
  if (t.empty()) throw InputError(poses_path, "no poses in file");
  if (format == io::TrajectoryFormat::kKitti) {
    if (!times_path.empty()) {
      io::AttachTimes(&t, io::ReadTimes(times_path), times_path);
    } else {
      for (std::size_t i = 0; i < t.size(); ++i)
        t.poses[i].timestamp = static_cast<double>(i) / fps;
      t.has_timestamps = true;
    }
    return t;
  }
  const geometry::SE3 first_inverse = t.poses.front().pose.inverse();
  for (auto& p : t.poses) p.pose = first_inverse * p.pose;
  return t;
}

std::string SequenceNameFor(const std::string& poses_path) {
  const std::string stem = std::filesystem::path(poses_path).stem().string();
  if (stem.size() == 2 && std::isdigit(static_cast<unsigned char>(stem[0])) &&
      std::isdigit(static_cast<unsigned char>(stem[1])))
    return stem;
  return "00";
}

}  // namespace hgi::sim
