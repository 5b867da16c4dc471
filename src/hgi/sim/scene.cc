#include "hgi/sim/scene.h"

namespace hgi::sim {

namespace {
Eigen::Vector3f F(const Eigen::Vector3d& v) { return v.cast<float>(); }
}  // namespace

void AddWall(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double y_base, double y_top,
             const Eigen::Vector3d& outward, const UvRect& uv, int texture, const Lighting& light,
             std::vector<Triangle>* out) {
  // The viewer looks along -outward; its right is down x forward = outward x down.
  const Eigen::Vector3d right = outward.cross(kDown);
  const bool a_is_left = a.dot(right) <= b.dot(right);
  Eigen::Vector3d l = a_is_left ? a : b;
  Eigen::Vector3d r = a_is_left ? b : a;
  const Eigen::Vector3d lb(l.x(), y_base, l.z()), rb(r.x(), y_base, r.z());
  const Eigen::Vector3d lt(l.x(), y_top, l.z()), rt(r.x(), y_top, r.z());
  const float shade = light.shade(outward);
  const Eigen::Vector2f uv_lb(uv.u0, uv.v1), uv_rb(uv.u1, uv.v1), uv_rt(uv.u1, uv.v0),
      uv_lt(uv.u0, uv.v0);
  // Winding chosen so that (p1 - p0) x (p2 - p0) points outward (the rasteriser's front).
  const bool flip = (rb - lb).cross(rt - lb).dot(outward) < 0;
  Triangle t1{{F(lb), F(rb), F(rt)}, {uv_lb, uv_rb, uv_rt}, texture, shade, -1, false};
  Triangle t2{{F(lb), F(rt), F(lt)}, {uv_lb, uv_rt, uv_lt}, texture, shade, -1, false};
  if (flip) {
    std::swap(t1.p[1], t1.p[2]);
    std::swap(t1.uv[1], t1.uv[2]);
    std::swap(t2.p[1], t2.p[2]);
    std::swap(t2.uv[1], t2.uv[2]);
  }
  out->push_back(t1);
  out->push_back(t2);
}

void AddTop(const std::array<Eigen::Vector3d, 4>& c, const UvRect& uv, int texture, float shade,
            std::vector<Triangle>* out) {
  const Eigen::Vector2f t0(uv.u0, uv.v0), t1(uv.u1, uv.v0), t2(uv.u1, uv.v1), t3(uv.u0, uv.v1);
  Triangle a{{F(c[0]), F(c[1]), F(c[2])}, {t0, t1, t2}, texture, shade, -1, false};
  Triangle b{{F(c[0]), F(c[2]), F(c[3])}, {t0, t2, t3}, texture, shade, -1, false};
  // Seen from above means the normal points up (-y).
  const Eigen::Vector3d n = (c[1] - c[0]).cross(c[2] - c[0]);
  if (n.dot(-kDown) < 0) {
    std::swap(a.p[1], a.p[2]);
    std::swap(a.uv[1], a.uv[2]);
    std::swap(b.p[1], b.p[2]);
    std::swap(b.uv[1], b.uv[2]);
  }
  out->push_back(a);
  out->push_back(b);
}

void AddBox(const Eigen::Vector3d& base_centre, const Eigen::Vector3d& forward, double length,
            double width, double height, const BoxUv& uv, int texture, const Lighting& light,
            std::vector<Triangle>* out) {
  const Eigen::Vector3d f = forward.normalized();
  const Eigen::Vector3d right = kDown.cross(f);
  const double y_base = base_centre.y();
  const double y_top = y_base - height;
  const Eigen::Vector3d fl = base_centre + f * (length / 2) - right * (width / 2);
  const Eigen::Vector3d fr = base_centre + f * (length / 2) + right * (width / 2);
  const Eigen::Vector3d bl = base_centre - f * (length / 2) - right * (width / 2);
  const Eigen::Vector3d br = base_centre - f * (length / 2) + right * (width / 2);
  AddWall(fl, fr, y_base, y_top, f, uv.front, texture, light, out);
  AddWall(bl, br, y_base, y_top, -f, uv.back, texture, light, out);
  AddWall(fr, br, y_base, y_top, right, uv.right, texture, light, out);
  AddWall(fl, bl, y_base, y_top, -right, uv.left, texture, light, out);
  const Eigen::Vector3d up(0, -height, 0);
  AddTop({fl + up, fr + up, br + up, bl + up}, uv.top, texture, light.shade(-kDown), out);
}

}  // namespace hgi::sim
