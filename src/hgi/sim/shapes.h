#pragma once
// Built-in trajectories for the simulator, driven like a car: a closed loop around a block, a
// figure eight through one crossing, and an out-and-back route that revisits a street in the
// opposite direction. Poses follow the KITTI conventions: camera x right, y down, z forward,
// camera-to-world with the world equal to the first camera frame, so the path lies in the
// x-z plane at y = 0.

#include <string>

#include "hgi/io/trajectory.h"

namespace hgi::sim {

enum class Shape { kLoop, kEight, kReverse };

/// "loop", "eight" or "reverse"; throws InputError for anything else.
Shape ParseShape(const std::string& name);
std::string ToString(Shape shape);

struct ShapeSettings {
  Shape shape = Shape::kLoop;
  double fps = 10.0;                ///< frames per second (KITTI records at 10 Hz)
  double speed = 8.0;               ///< metres per second along the path
  int laps = 2;                     ///< times around for loop and eight (the end meets the start)
  double block_length = 120.0;      ///< loop: long side of the block, metres
  double block_width = 70.0;        ///< loop: short side of the block, metres
  double corner_radius = 12.0;      ///< radius of the 90 degree turns, metres
  double lobe_size = 80.0;          ///< eight: side of each of the two square lobes, metres
  double street_length = 140.0;     ///< reverse: length of the first and last street, metres
  double cross_street_length = 90;  ///< reverse: length of the street after the first turn
  double lane_offset = 3.5;         ///< reverse: the way back runs this far to the left, metres
};

/// Samples the shape at speed / fps metres a frame, timestamps i / fps.
io::Trajectory MakeShapeTrajectory(const ShapeSettings& settings);

/// Length of one lap (loop, eight) or of the whole route (reverse), metres.
double ShapeLapLength(const ShapeSettings& settings);

}  // namespace hgi::sim
