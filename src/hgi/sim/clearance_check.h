#pragma once
// What the world's ground looks like from each camera of a trajectory, measured on the world's
// triangles: the road surface directly under the camera, and ground seen from below (the
// underside of a road of another level, never the camera's own road, which it sees from
// above) inside the view frustum. A frame is bad when the camera is too close to (or far
// from) its road, or when a surface seen from below comes within a car's height above it:
// the defects that made the KITTI 02 and 08 renders void (docs/SIMULATOR.md "Road levels").

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "hgi/geometry/camera.h"
#include "hgi/geometry/se3.h"
#include "hgi/sim/world.h"

namespace hgi::sim {

struct ClearanceCheckSettings {
  /// Ground looked at up to this far ahead along the optical axis, metres: what decides
  /// tracking (ORB-SLAM2 triangulates most map points within a few tens of metres).
  double view_range = 30.0;
  double near_plane = 0.1;  ///< metres; nearer ground is not in the image
  /// Ground seen from below must be at least this far above the camera, metres: a car's
  /// roof (1.5 m above the road, 0.15 m below the camera) plus a metre; an overpass deck
  /// (4.5 m above the road) is 2.85 m above the camera.
  double min_clearance_above = 2.5;
  /// ... where it covers at least this share of the image: a crossing street that rises
  /// ahead shows a sliver of its underside at the horizon (under 4% of the image in KITTI
  /// 00-10), the other level's road over the camera a third of it and more.
  double min_share = 0.05;
  /// The ground under the camera is looked for also this far ahead, behind and to both
  /// sides, metres, so a crack between two ribbons is not a missing road.
  double height_probe = 0.5;
  /// The camera's height above the ground directly under it must lie in this range, metres:
  /// the lower bound is WorldSettings::min_camera_height (KITTI 00's shared road leaves
  /// 0.75 m at worst, and its renders are kept as they are); the upper one is the camera
  /// height plus WorldSettings::overpass_clearance, the most a shared road can lie below a
  /// pass over it.
  double min_camera_height = 0.65;  ///< 0.7 less 5 cm: the ribbon is linear between samples
  double max_camera_height = 1.65 + 4.5;
};

/// One frame: metres, +inf where there is nothing.
struct FrameClearance {
  /// Camera above the nearest ground surface directly under it.
  double height = std::numeric_limits<double>::infinity();
  /// Lowest point, above the camera, of ground seen from below inside the view (or directly
  /// over the camera); negative when such a surface reaches below the camera's height.
  double clearance = std::numeric_limits<double>::infinity();
  double rise = 0;   ///< highest point of that ground above the camera
  double share = 0;  ///< share of the image it covers (overlaps counted twice)
};

std::vector<FrameClearance> MeasureClearance(const World& world,
                                             const std::vector<geometry::SE3>& poses,
                                             const geometry::PinholeCamera& camera,
                                             const ClearanceCheckSettings& settings);

bool IsBadClearance(const FrameClearance& frame, const ClearanceCheckSettings& settings);

/// Bad frames as ranges with their worst figures, one range a line, e.g.
/// "frames 1687-1718 (32): clearance 0.42 m, height 1.65-1.65 m"; empty when none.
std::string DescribeBadFrames(const std::vector<FrameClearance>& frames,
                              const ClearanceCheckSettings& settings);
std::size_t CountBadFrames(const std::vector<FrameClearance>& frames,
                           const ClearanceCheckSettings& settings);

}  // namespace hgi::sim
