#include "hgi/sim/shapes.h"

#include <cmath>
#include <vector>

#include "hgi/util/error.h"

namespace hgi::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// One piece of a turtle program: a straight (radius 0) or an arc turning by `angle`
/// radians (positive to the right, seen from above with y down).
struct Piece {
  double length = 0;
  double radius = 0;
  double angle = 0;
};

Piece Straight(double length) { return {length, 0, 0}; }
Piece Turn(double degrees, double radius) {
  const double angle = degrees * kPi / 180.0;
  return {std::abs(angle) * radius, radius, angle};
}

std::vector<Piece> Program(const ShapeSettings& s) {
  const double r = s.corner_radius;
  switch (s.shape) {
    case Shape::kLoop: {
      const double half_long = (s.block_length - 2 * r) / 2;
      const double short_side = s.block_width - 2 * r;
      return {Straight(half_long),     Turn(90, r), Straight(short_side), Turn(90, r),
              Straight(2 * half_long), Turn(90, r), Straight(short_side), Turn(90, r),
              Straight(half_long)};
    }
    case Shape::kEight: {
      // Two square lobes sharing one corner, the crossing: right turns around the first,
      // straight over the crossing, left turns around the second.
      const double edge = s.lobe_size - r;
      const double side = s.lobe_size - 2 * r;
      return {Straight(edge), Turn(90, r),        Straight(side), Turn(90, r),    Straight(side),
              Turn(90, r),    Straight(2 * edge), Turn(-90, r),   Straight(side), Turn(-90, r),
              Straight(side), Turn(-90, r),       Straight(edge)};
    }
    case Shape::kReverse: {
      // Out, right turn, a U-turn to the left onto the other lane, and back the same way.
      const double back_radius = r + s.lane_offset;
      return {Straight(s.street_length),       Turn(90, r),
              Straight(s.cross_street_length), Turn(-180, s.lane_offset / 2),
              Straight(s.cross_street_length), Turn(-90, back_radius),
              Straight(s.street_length)};
    }
  }
  return {};
}

struct TurtleState {
  double x = 0, z = 0, heading = 0;  ///< heading 0 looks along +z, positive turns toward +x
};

TurtleState Advance(const TurtleState& start, const Piece& piece, double distance) {
  TurtleState out = start;
  if (piece.radius <= 0) {
    out.x += distance * std::sin(start.heading);
    out.z += distance * std::cos(start.heading);
    return out;
  }
  const double curvature = (piece.angle > 0 ? 1.0 : -1.0) / piece.radius;
  out.heading = start.heading + curvature * distance;
  out.x += (std::cos(start.heading) - std::cos(out.heading)) / curvature;
  out.z += (std::sin(out.heading) - std::sin(start.heading)) / curvature;
  return out;
}

geometry::SE3 PoseAt(const TurtleState& t) {
  const Eigen::Vector3d forward(std::sin(t.heading), 0, std::cos(t.heading));
  const Eigen::Vector3d down(0, 1, 0);
  Eigen::Matrix3d R;
  R.col(0) = down.cross(forward);
  R.col(1) = down;
  R.col(2) = forward;
  return geometry::SE3(R, Eigen::Vector3d(t.x, 0, t.z));
}

double ProgramLength(const std::vector<Piece>& program) {
  double total = 0;
  for (const auto& p : program) total += p.length;
  return total;
}

}  // namespace

Shape ParseShape(const std::string& name) {
  if (name == "loop") return Shape::kLoop;
  if (name == "eight") return Shape::kEight;
  if (name == "reverse") return Shape::kReverse;
  throw InputError("", "unknown shape '" + name + "' (expected loop, eight or reverse)");
}

std::string ToString(Shape shape) {
  switch (shape) {
    case Shape::kLoop:
      return "loop";
    case Shape::kEight:
      return "eight";
    case Shape::kReverse:
      return "reverse";
  }
  return "unknown";
}

double ShapeLapLength(const ShapeSettings& settings) { return ProgramLength(Program(settings)); }

io::Trajectory MakeShapeTrajectory(const ShapeSettings& settings) {
  if (settings.fps <= 0 || settings.speed <= 0)
    throw InputError("", "shape: --fps and --speed must be positive");
  if (settings.laps < 1) throw InputError("", "shape: --laps must be at least 1");
  if (settings.corner_radius <= 0 || settings.block_length < 2 * settings.corner_radius ||
      settings.block_width < 2 * settings.corner_radius ||
      settings.lobe_size < 2 * settings.corner_radius || settings.lane_offset <= 0)
    throw InputError("", "shape: the block sizes must exceed twice the corner radius");
  const std::vector<Piece> program = Program(settings);
  const double lap = ProgramLength(program);
  const int repeats = settings.shape == Shape::kReverse ? 1 : settings.laps;
  const double total = lap * repeats;
  const double step = settings.speed / settings.fps;
  const auto frames = static_cast<std::size_t>(std::floor(total / step + 1e-9)) + 1;

  io::Trajectory trajectory;
  trajectory.poses.reserve(frames);
  TurtleState piece_start;
  std::size_t piece = 0;
  double piece_begin = 0;  // arc length at which `piece` starts
  for (std::size_t i = 0; i < frames; ++i) {
    const double s = static_cast<double>(i) * step;
    // Pieces repeat lap after lap; a closed lap returns the turtle to the origin and heading.
    while (piece_begin + program[piece % program.size()].length < s &&
           piece + 1 < program.size() * static_cast<std::size_t>(repeats)) {
      const Piece& p = program[piece % program.size()];
      piece_start = Advance(piece_start, p, p.length);
      piece_begin += p.length;
      ++piece;
    }
    const TurtleState at = Advance(piece_start, program[piece % program.size()], s - piece_begin);
    trajectory.poses.push_back({static_cast<double>(i) / settings.fps, PoseAt(at)});
  }
  return trajectory;
}

}  // namespace hgi::sim
