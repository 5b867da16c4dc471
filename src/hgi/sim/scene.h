#pragma once
// The primitives the rasteriser draws: textured world-space triangles, and helpers that build
// walls and boxes from them with the texture upright and unmirrored for a viewer in front.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hgi::sim {

/// World "down" in the KITTI convention (camera y).
inline const Eigen::Vector3d kDown(0, 1, 0);

struct Triangle {
  std::array<Eigen::Vector3f, 3> p;
  /// Texture coordinates in texture widths/heights (1 = the whole texture once; wraps).
  std::array<Eigen::Vector2f, 3> uv;
  int texture = 0;
  float shade = 1.f;  ///< lighting factor applied to the texture
  /// Ground surfaces (road, sidewalk) are painted first, in increasing layer, each over the
  /// last without a depth test, so coplanar or nearly coplanar ribbons (a road over the
  /// sidewalk of a crossing street, two passes at slightly different heights) never fight.
  /// -1: a solid surface, drawn afterwards with the depth test.
  int ground_layer = -1;
  bool two_sided = false;
  /// Ground with a road of another level above or below it (within WorldSettings::
  /// level_reach): painted before the camera's own level, so the road it drives on is the
  /// one it sees.
  bool stacked = false;
};

/// Where a wall's texture goes: the rectangle [u0, u1] x [v0, v1] of texture coordinates,
/// v0 at the top edge of the wall.
struct UvRect {
  float u0 = 0, v0 = 0, u1 = 1, v1 = 1;
};

/// Lambertian shading for a surface with outward normal `normal`.
struct Lighting {
  Eigen::Vector3d to_sun = Eigen::Vector3d(0.55, -0.6, -0.58).normalized();  ///< unit, y down
  double ambient = 0.62;  ///< share of light that reaches every surface
  double diffuse = 0.5;   ///< scale of the sunlit part
  float shade(const Eigen::Vector3d& normal) const {
    return static_cast<float>(ambient + diffuse * std::max(0.0, normal.dot(to_sun)));
  }
};

/// Adds a vertical wall standing on the base edge (a, b) between heights y_base and y_top
/// (y down, so y_top < y_base), facing `outward` (horizontal). Texture u runs left to right
/// and v top to bottom as seen by a viewer in front of the wall.
void AddWall(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double y_base, double y_top,
             const Eigen::Vector3d& outward, const UvRect& uv, int texture, const Lighting& light,
             std::vector<Triangle>* out);

/// Adds a horizontal quad (corners in order around it) seen from above, as a roof or a car top.
void AddTop(const std::array<Eigen::Vector3d, 4>& corners, const UvRect& uv, int texture,
            float shade, std::vector<Triangle>* out);

/// A box standing on the ground: footprint centre, unit forward (horizontal), length along
/// forward, width, the y of its base and its height. Faces: sides, front, back and top.
struct BoxUv {
  UvRect left, right, front, back, top;
};
void AddBox(const Eigen::Vector3d& base_centre, const Eigen::Vector3d& forward, double length,
            double width, double height, const BoxUv& uv, int texture, const Lighting& light,
            std::vector<Triangle>* out);

/// Signed distance in the ground (x-z) plane, ignoring height.
inline double GroundDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double dx = a.x() - b.x(), dz = a.z() - b.z();
  return std::sqrt(dx * dx + dz * dz);
}

}  // namespace hgi::sim
