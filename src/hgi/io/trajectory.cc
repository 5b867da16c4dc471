#include "hgi/io/trajectory.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "hgi/io/text_table.h"
#include "hgi/util/error.h"

namespace hgi::io {

std::vector<double> Trajectory::timestamps() const {
  std::vector<double> t;
  t.reserve(poses.size());
  for (const auto& p : poses) t.push_back(p.timestamp);
  return t;
}

std::vector<Eigen::Vector3d> Trajectory::positions() const {
  std::vector<Eigen::Vector3d> p;
  p.reserve(poses.size());
  for (const auto& s : poses) p.push_back(s.pose.translation());
  return p;
}

double Trajectory::length() const {
  double len = 0;
  for (std::size_t i = 1; i < poses.size(); ++i)
    len += (poses[i].pose.translation() - poses[i - 1].pose.translation()).norm();
  return len;
}

TrajectoryFormat ParseTrajectoryFormat(const std::string& name) {
  if (name == "auto") return TrajectoryFormat::kAuto;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "euroc") return TrajectoryFormat::kEuroc;
  throw InputError("", "unknown trajectory format '" + name + "' (expected auto, kitti, tum or euroc)");
}

std::string ToString(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kAuto: return "auto";
    case TrajectoryFormat::kKitti: return "kitti";
    case TrajectoryFormat::kTum: return "tum";
    case TrajectoryFormat::kEuroc: return "euroc";
  }
  return "unknown";
}

TrajectoryFormat DetectTrajectoryFormat(const std::string& path) {
  const TextTable table = ReadTextTable(path);
  if (table.rows.empty()) throw InputError(path, "no poses in file");
  if (table.comma_separated && table.rows.front().values.size() >= 8) return TrajectoryFormat::kEuroc;
  const std::size_t n = table.rows.front().values.size();
  if (n == 12) return TrajectoryFormat::kKitti;
  if (n == 8) return TrajectoryFormat::kTum;
  throw InputError(path, "line " + std::to_string(table.rows.front().line) + " has " + std::to_string(n) +
                             " numbers; expected 12 (KITTI), 8 (TUM) or an EuRoC CSV");
}

namespace {

void RequireColumns(const std::string& path, const TextTable& table, std::size_t n, const char* format) {
  if (table.rows.empty()) throw InputError(path, "no poses in file");
  for (const auto& row : table.rows)
    if (row.values.size() < n || (n != 17 && row.values.size() != n))
      throw InputError(path, "line " + std::to_string(row.line) + " has " + std::to_string(row.values.size()) +
                                 " numbers, a " + format + " line has " + std::to_string(n));
}

Eigen::Quaterniond CheckedQuaternion(const std::string& path, int line, double w, double x, double y, double z) {
  Eigen::Quaterniond q(w, x, y, z);
  const double n = q.norm();
  if (!(n > 0.5 && n < 1.5)) throw InputError(path, "line " + std::to_string(line) + ": quaternion is not unit");
  return q.normalized();
}

}  // namespace

Trajectory ReadKittiPoses(const std::string& path) {
  const TextTable table = ReadTextTable(path);
  RequireColumns(path, table, 12, "KITTI");
  Trajectory traj;
  traj.has_timestamps = false;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& v = table.rows[i].values;
    Eigen::Matrix<double, 3, 4> T;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = v[static_cast<std::size_t>(r * 4 + c)];
    const Eigen::Matrix3d R = T.leftCols<3>();
    if (std::abs(R.determinant() - 1.0) > 1e-2)
      throw InputError(path, "line " + std::to_string(table.rows[i].line) + ": rotation is not orthonormal");
    traj.poses.push_back({static_cast<double>(i), geometry::SE3::FromMatrix3x4(T)});
  }
  return traj;
}

Trajectory ReadTumTrajectory(const std::string& path) {
  const TextTable table = ReadTextTable(path);
  RequireColumns(path, table, 8, "TUM");
  Trajectory traj;
  for (const auto& row : table.rows) {
    const auto& v = row.values;
    traj.poses.push_back({v[0], geometry::SE3(CheckedQuaternion(path, row.line, v[7], v[4], v[5], v[6]),
                                              Eigen::Vector3d(v[1], v[2], v[3]))});
  }
  return traj;
}

Trajectory ReadEurocGroundTruth(const std::string& path) {
  const TextTable table = ReadTextTable(path);
  if (table.rows.empty()) throw InputError(path, "no poses in file");
  Trajectory traj;
  for (const auto& row : table.rows) {
    const auto& v = row.values;
    if (v.size() < 8)
      throw InputError(path, "line " + std::to_string(row.line) + " has " + std::to_string(v.size()) +
                                 " values, an EuRoC ground-truth line has at least 8");
    // Timestamps in nanoseconds; quaternion stored w x y z.
    traj.poses.push_back({v[0] * 1e-9, geometry::SE3(CheckedQuaternion(path, row.line, v[4], v[5], v[6], v[7]),
                                                     Eigen::Vector3d(v[1], v[2], v[3]))});
  }
  return traj;
}

Trajectory ReadTrajectory(const std::string& path, TrajectoryFormat format) {
  if (format == TrajectoryFormat::kAuto) format = DetectTrajectoryFormat(path);
  switch (format) {
    case TrajectoryFormat::kKitti: return ReadKittiPoses(path);
    case TrajectoryFormat::kTum: return ReadTumTrajectory(path);
    case TrajectoryFormat::kEuroc: return ReadEurocGroundTruth(path);
    case TrajectoryFormat::kAuto: break;
  }
  throw InputError(path, "unknown trajectory format");
}

std::vector<double> ReadTimes(const std::string& path) {
  const TextTable table = ReadTextTable(path);
  if (table.rows.empty()) throw InputError(path, "no timestamps in file");
  std::vector<double> times;
  for (const auto& row : table.rows) {
    if (row.values.size() != 1)
      throw InputError(path, "line " + std::to_string(row.line) + " should hold one timestamp");
    times.push_back(row.values[0]);
  }
  return times;
}

void AttachTimes(Trajectory* trajectory, const std::vector<double>& times, const std::string& times_path) {
  if (times.size() != trajectory->size())
    throw InputError(times_path, std::to_string(times.size()) + " timestamps for " +
                                     std::to_string(trajectory->size()) + " poses");
  for (std::size_t i = 0; i < times.size(); ++i) trajectory->poses[i].timestamp = times[i];
  trajectory->has_timestamps = true;
}

namespace {
std::ofstream OpenForWrite(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot open for writing");
  return out;
}
void CheckWritten(std::ofstream& out, const std::string& path) {
  out.flush();
  if (!out) throw InputError(path, "write failed");
}
}  // namespace

void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory) {
  auto out = OpenForWrite(path);
  out << "# timestamp tx ty tz qx qy qz qw\n";
  for (const auto& p : trajectory.poses) {
    const auto& t = p.pose.translation();
    const auto& q = p.pose.rotation();
    out << std::fixed << std::setprecision(6) << p.timestamp << std::setprecision(9) << ' ' << t.x() << ' '
        << t.y() << ' ' << t.z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
  CheckWritten(out, path);
}

void WriteKittiPoses(const std::string& path, const Trajectory& trajectory) {
  auto out = OpenForWrite(path);
  out << std::scientific << std::setprecision(9);
  for (const auto& p : trajectory.poses) {
    const Eigen::Matrix<double, 3, 4> T = p.pose.matrix3x4();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out << T(r, c) << ((r == 2 && c == 3) ? '\n' : ' ');
  }
  CheckWritten(out, path);
}

void WriteEurocGroundTruth(const std::string& path, const Trajectory& trajectory) {
  auto out = OpenForWrite(path);
  out << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z []\n";
  for (const auto& p : trajectory.poses) {
    const auto& t = p.pose.translation();
    const auto& q = p.pose.rotation();
    out << static_cast<long long>(std::llround(p.timestamp * 1e9)) << std::setprecision(9) << ',' << t.x() << ','
        << t.y() << ',' << t.z() << ',' << q.w() << ',' << q.x() << ',' << q.y() << ',' << q.z() << '\n';
  }
  CheckWritten(out, path);
}

void WriteTrajectory(const std::string& path, const Trajectory& trajectory, TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kKitti: return WriteKittiPoses(path, trajectory);
    case TrajectoryFormat::kEuroc: return WriteEurocGroundTruth(path, trajectory);
    case TrajectoryFormat::kTum:
    case TrajectoryFormat::kAuto: return WriteTumTrajectory(path, trajectory);
  }
}

}  // namespace hgi::io
