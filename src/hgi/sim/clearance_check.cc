#include "hgi/sim/clearance_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hgi::sim {

namespace {

constexpr double kFlatNormal = 1e-6;  // |normal.y| below this: a vertical triangle, not ground

using Polygon = std::vector<Eigen::Vector3d>;

/// Sutherland-Hodgman: the part of `poly` where dist(p) >= 0.
template <typename F>
Polygon ClipBy(const Polygon& poly, F&& dist) {
  Polygon out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
    const double da = dist(a), db = dist(b);
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

/// Height (y, down) of the triangle's plane over c's ground position, if c lies over the
/// triangle (`inside`) or anyway (the plane extended).
bool PlaneY(const Triangle& t, const Eigen::Vector3d& c, double* y, bool* inside) {
  const Eigen::Vector2d a(t.p[0].x(), t.p[0].z()), b(t.p[1].x(), t.p[1].z()),
      d(t.p[2].x(), t.p[2].z()), q(c.x(), c.z());
  const double area = (b - a).x() * (d - a).y() - (b - a).y() * (d - a).x();
  if (std::abs(area) < kFlatNormal) return false;
  const double l1 = ((q - a).x() * (d - a).y() - (q - a).y() * (d - a).x()) / area;
  const double l2 = ((b - a).x() * (q - a).y() - (b - a).y() * (q - a).x()) / area;
  constexpr double kOnEdge = 1e-6;  // a point on a shared edge belongs to both triangles
  *inside = l1 >= -kOnEdge && l2 >= -kOnEdge && l1 + l2 <= 1 + kOnEdge;
  *y = (1 - l1 - l2) * t.p[0].y() + l1 * t.p[1].y() + l2 * t.p[2].y();
  return true;
}

}  // namespace

std::vector<FrameClearance> MeasureClearance(const World& world,
                                             const std::vector<geometry::SE3>& poses,
                                             const geometry::PinholeCamera& camera,
                                             const ClearanceCheckSettings& s) {
  // The frustum in camera coordinates: x / z and y / z between the image borders.
  const double x0 = -camera.cx / camera.fx, x1 = (camera.width - 1 - camera.cx) / camera.fx;
  const double y0 = -camera.cy / camera.fy, y1 = (camera.height - 1 - camera.cy) / camera.fy;
  // Anything within view_range ahead lies within this ground distance of the camera.
  const double reach =
      s.view_range * std::sqrt(1 + std::max(x0 * x0, x1 * x1) + std::max(y0 * y0, y1 * y1));
  std::vector<FrameClearance> out(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d c = poses[i].translation();
    const Eigen::Matrix3d R = poses[i].rotationMatrix();  // camera to world
    FrameClearance& f = out[i];
    // The ground under the camera, probed also a little around it: a crack between two
    // ribbons right under the camera is not a missing road.
    const Eigen::Vector3d ahead = R.col(2) * s.height_probe, right = R.col(0) * s.height_probe;
    const std::array<Eigen::Vector3d, 5> probes{c, c + ahead, c - ahead, c + right, c - right};
    world.forEachTriangleNear(c, reach, [&](int id) {
      const Triangle& t = world.triangles()[static_cast<std::size_t>(id)];
      if (t.ground_layer < 0) return;
      double plane_y = 0;
      bool inside = false;
      if (!PlaneY(t, c, &plane_y, &inside)) return;
      for (const Eigen::Vector3d& probe : probes) {
        double y = 0;
        bool over = false;
        if (PlaneY(t, probe, &y, &over) && over && y > c.y())
          f.height = std::min(f.height, y - c.y());
      }
      if (plane_y >= c.y()) return;  // seen from above: the camera's own kind of road
      if (inside) f.clearance = std::min(f.clearance, c.y() - plane_y);
      Polygon poly;
      for (const auto& p : t.p) poly.push_back(R.transpose() * (p.cast<double>() - c));
      poly = ClipBy(poly, [&](const Eigen::Vector3d& p) { return p.z() - s.near_plane; });
      poly = ClipBy(poly, [&](const Eigen::Vector3d& p) { return s.view_range - p.z(); });
      poly = ClipBy(poly, [&](const Eigen::Vector3d& p) { return p.x() - x0 * p.z(); });
      poly = ClipBy(poly, [&](const Eigen::Vector3d& p) { return x1 * p.z() - p.x(); });
      poly = ClipBy(poly, [&](const Eigen::Vector3d& p) { return p.y() - y0 * p.z(); });
      poly = ClipBy(poly, [&](const Eigen::Vector3d& p) { return y1 * p.z() - p.y(); });
      // Heights above the camera of the part in view; a part wholly below the camera's
      // height is ground beside or below it, not over it.
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const auto& p : poly) {
        lo = std::min(lo, -(R * p).y());
        hi = std::max(hi, -(R * p).y());
      }
      if (hi > 0) {
        f.clearance = std::min(f.clearance, lo);
        f.rise = std::max(f.rise, hi);
        // Image share of the part in view (shoelace on the normalised image plane).
        double area = 0;
        for (std::size_t k = 0; k < poly.size(); ++k) {
          const Eigen::Vector3d& a = poly[k];
          const Eigen::Vector3d& b = poly[(k + 1) % poly.size()];
          area += (a.x() / a.z()) * (b.y() / b.z()) - (b.x() / b.z()) * (a.y() / a.z());
        }
        f.share += std::abs(area) / 2 / ((x1 - x0) * (y1 - y0));
      }
    });
  }
  return out;
}

bool IsBadClearance(const FrameClearance& f, const ClearanceCheckSettings& s) {
  return (f.clearance < s.min_clearance_above && f.share >= s.min_share) ||
         !(f.height >= s.min_camera_height) || !(f.height <= s.max_camera_height);
}

std::size_t CountBadFrames(const std::vector<FrameClearance>& frames,
                           const ClearanceCheckSettings& s) {
  return static_cast<std::size_t>(std::count_if(
      frames.begin(), frames.end(), [&](const FrameClearance& f) { return IsBadClearance(f, s); }));
}

std::string DescribeBadFrames(const std::vector<FrameClearance>& frames,
                              const ClearanceCheckSettings& s) {
  std::string out;
  for (std::size_t i = 0; i < frames.size();) {
    if (!IsBadClearance(frames[i], s)) {
      ++i;
      continue;
    }
    std::size_t end = i;
    double clearance = frames[i].clearance, lo = frames[i].height, hi = lo;
    for (; end < frames.size() && IsBadClearance(frames[end], s); ++end) {
      clearance = std::min(clearance, frames[end].clearance);
      lo = std::min(lo, frames[end].height);
      hi = std::max(hi, frames[end].height);
    }
    double rise = 0, share = 0;
    for (std::size_t j = i; j < end; ++j) {
      rise = std::max(rise, frames[j].rise);
      share = std::max(share, frames[j].share);
    }
    char line[200];
    std::snprintf(
        line, sizeof(line),
        "frames %zu-%zu (%zu): clearance %.2f m, height %.2f-%.2f m, rise %.2f m, share %.3f\n", i,
        end - 1, end - i, clearance, lo, hi, rise, share);
    out += line;
    i = end;
  }
  return out;
}

}  // namespace hgi::sim
