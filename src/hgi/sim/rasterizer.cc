#include "hgi/sim/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hgi/sim/world.h"

namespace hgi::sim {

namespace {
constexpr double kMinArea = 1e-9;  // screen area below which a triangle is dropped, px^2
// Ids below this keep the paint order of ground layers exact in a float.
constexpr float kGroundLayerStride = 8388608.f;  // 2^23
// Triangles beyond the world's (vehicles) get ids after every world id.
constexpr int kExtraIdBase = 1 << 22;
// Ground of another road level is painted this many layers before the lowest layer, under
// every ribbon of the camera's own level.
constexpr int kOtherLevelLayers = 2;

Eigen::Vector3f Lerp(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float t) {
  return a + t * (b - a);
}
Eigen::Vector2f Lerp(const Eigen::Vector2f& a, const Eigen::Vector2f& b, float t) {
  return a + t * (b - a);
}
}  // namespace

Rasterizer::Rasterizer(const geometry::PinholeCamera& camera, const RasterSettings& settings)
    : camera_(camera), settings_(settings) {
  color_.create(camera.height, camera.width, CV_32F);
  inverse_depth_.create(camera.height, camera.width, CV_32F);
}

void Rasterizer::gather(const Triangle& t, int id, const TextureBank& bank,
                        const Eigen::Matrix3f& R, const Eigen::Vector3f& tr) {
  CameraTriangle c;
  const auto near = static_cast<float>(settings_.near_plane);
  const auto far = static_cast<float>(settings_.far_distance);
  int behind = 0, beyond = 0;
  for (int i = 0; i < 3; ++i) {
    c.p[i] = R * t.p[i] + tr;
    behind += c.p[i].z() < near;
    beyond += c.p[i].z() > far;
  }
  if (behind == 3 || beyond == 3) return;
  if (!t.two_sided) {
    const Eigen::Vector3f n = (c.p[1] - c.p[0]).cross(c.p[2] - c.p[0]);
    if (n.dot(c.p[0]) >= 0) return;  // facing away from the camera at the origin
  }
  if (behind == 0) {
    // Frustum test: all vertices beyond the same image border.
    const auto fx = static_cast<float>(camera_.fx), fy = static_cast<float>(camera_.fy);
    const auto cx = static_cast<float>(camera_.cx), cy = static_cast<float>(camera_.cy);
    const auto w = static_cast<float>(camera_.width - 1),
               h = static_cast<float>(camera_.height - 1);
    int left = 0, right = 0, top = 0, bottom = 0;
    for (const auto& p : c.p) {
      const float sx = fx * p.x() + cx * p.z(), sy = fy * p.y() + cy * p.z();
      left += sx < 0;
      right += sx > w * p.z();
      top += sy < 0;
      bottom += sy > h * p.z();
    }
    if (left == 3 || right == 3 || top == 3 || bottom == 3) return;
  }
  c.texture = &bank[t.texture];
  const Eigen::Vector2f size(static_cast<float>(c.texture->width()),
                             static_cast<float>(c.texture->height()));
  for (int i = 0; i < 3; ++i) c.uv[i] = t.uv[i].cwiseProduct(size);
  c.shade = t.shade;
  if (t.ground_layer >= 0) {
    // Paint order: layer first, then a fixed id, so the same ribbon wins in every frame.
    // Ground of another level than the camera's road is painted first: seen from an upper
    // road, the street below must not cover it.
    int layer = t.ground_layer;
    if (t.stacked) {
      const float y = (t.p[0].y() + t.p[1].y() + t.p[2].y()) / 3.f;
      if (std::abs(y - own_road_y_) > level_tolerance_) layer -= kOtherLevelLayers;
    }
    c.key = static_cast<float>(layer) * kGroundLayerStride + static_cast<float>(id);
    ground_.push_back(c);
  } else {
    c.key = std::max(near, std::min({c.p[0].z(), c.p[1].z(), c.p[2].z()}));
    solid_.push_back(c);
  }
}

const cv::Mat& Rasterizer::render(const World& world, const std::vector<Triangle>& extra,
                                  const geometry::SE3& T_wc) {
  const geometry::SE3 T_cw = T_wc.inverse();
  const Eigen::Matrix3f R = T_cw.rotationMatrix().cast<float>();
  const Eigen::Vector3f tr = T_cw.translation().cast<float>();
  ground_.clear();
  solid_.clear();
  own_road_y_ = static_cast<float>(T_wc.translation().y() + world.settings().camera_height);
  level_tolerance_ = static_cast<float>(world.settings().level_clearance / 2);
  const auto& triangles = world.triangles();
  world.forEachTriangleNear(T_wc.translation(), settings_.far_distance, [&](int id) {
    gather(triangles[static_cast<std::size_t>(id)], id, world.textures(), R, tr);
  });
  for (std::size_t i = 0; i < extra.size(); ++i)
    gather(extra[i], kExtraIdBase + static_cast<int>(i), world.textures(), R, tr);
  drawGathered(T_wc);
  return color_;
}

const cv::Mat& Rasterizer::renderTriangles(const TextureBank& bank,
                                           const std::vector<Triangle>& triangles,
                                           const geometry::SE3& T_wc) {
  const geometry::SE3 T_cw = T_wc.inverse();
  const Eigen::Matrix3f R = T_cw.rotationMatrix().cast<float>();
  const Eigen::Vector3f tr = T_cw.translation().cast<float>();
  ground_.clear();
  solid_.clear();
  level_tolerance_ = std::numeric_limits<float>::infinity();  // no world, one level
  for (std::size_t i = 0; i < triangles.size(); ++i)
    gather(triangles[i], static_cast<int>(i), bank, R, tr);
  drawGathered(T_wc);
  return color_;
}

void Rasterizer::drawGathered(const geometry::SE3& T_wc) {
  // Stable order: equal keys keep the order the triangles were gathered in.
  const auto by_key = [](const CameraTriangle& a, const CameraTriangle& b) {
    return a.key < b.key;
  };
  std::stable_sort(ground_.begin(), ground_.end(), by_key);
  std::stable_sort(solid_.begin(), solid_.end(), by_key);
  inverse_depth_.setTo(0.f);
  for (const auto& t : ground_) drawClipped(t, false);
  for (const auto& t : solid_) drawClipped(t, true);
  finish(T_wc.rotationMatrix());
}

void Rasterizer::drawClipped(const CameraTriangle& t, bool depth_test) {
  const auto near = static_cast<float>(settings_.near_plane);
  int inside = 0;
  for (const auto& p : t.p) inside += p.z() >= near;
  if (inside == 3) return drawTriangle(t, depth_test);
  // Sutherland-Hodgman against z = near: the polygon has at most four vertices.
  std::array<Eigen::Vector3f, 4> p;
  std::array<Eigen::Vector2f, 4> uv;
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const bool in_i = t.p[i].z() >= near, in_j = t.p[j].z() >= near;
    if (in_i) {
      p[n] = t.p[i];
      uv[n++] = t.uv[i];
    }
    if (in_i != in_j) {
      const float s = (near - t.p[i].z()) / (t.p[j].z() - t.p[i].z());
      p[n] = Lerp(t.p[i], t.p[j], s);
      p[n].z() = near;
      uv[n++] = Lerp(t.uv[i], t.uv[j], s);
    }
  }
  for (int k = 1; k + 1 < n; ++k) {
    CameraTriangle c = t;
    c.p = {p[0], p[k], p[k + 1]};
    c.uv = {uv[0], uv[k], uv[k + 1]};
    drawTriangle(c, depth_test);
  }
}

void Rasterizer::drawTriangle(const CameraTriangle& t, bool depth_test) {
  double sx[3], sy[3], q[3], uq[3], vq[3];
  for (int i = 0; i < 3; ++i) {
    const double z = t.p[i].z();
    q[i] = 1.0 / z;
    sx[i] = camera_.fx * t.p[i].x() * q[i] + camera_.cx;
    sy[i] = camera_.fy * t.p[i].y() * q[i] + camera_.cy;
    uq[i] = t.uv[i].x() * q[i];
    vq[i] = t.uv[i].y() * q[i];
  }
  const double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sy[1] - sy[0]) * (sx[2] - sx[0]);
  if (std::abs(area) < kMinArea) return;
  const int x_min = std::max(0, static_cast<int>(std::ceil(std::min({sx[0], sx[1], sx[2]}))));
  const int x_max =
      std::min(camera_.width - 1, static_cast<int>(std::floor(std::max({sx[0], sx[1], sx[2]}))));
  const int y_min = std::max(0, static_cast<int>(std::ceil(std::min({sy[0], sy[1], sy[2]}))));
  const int y_max =
      std::min(camera_.height - 1, static_cast<int>(std::floor(std::max({sy[0], sy[1], sy[2]}))));
  if (x_min > x_max || y_min > y_max) return;

  // Attribute planes a(x, y) = a0 + ax (x - sx0) + ay (y - sy0).
  const auto plane = [&](const double* a, double* ax, double* ay) {
    *ax = ((a[1] - a[0]) * (sy[2] - sy[0]) - (a[2] - a[0]) * (sy[1] - sy[0])) / area;
    *ay = ((a[2] - a[0]) * (sx[1] - sx[0]) - (a[1] - a[0]) * (sx[2] - sx[0])) / area;
  };
  double qx, qy, ux, uy, vx, vy;
  plane(q, &qx, &qy);
  plane(uq, &ux, &uy);
  plane(vq, &vx, &vy);
  // Edge functions, positive inside whatever the winding on screen.
  const double sign = area > 0 ? 1.0 : -1.0;
  double ex[3], ey[3], e0[3];
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    ex[i] = -sign * (sy[j] - sy[i]);
    ey[i] = sign * (sx[j] - sx[i]);
    e0[i] = -(ex[i] * sx[i] + ey[i] * sy[i]);
  }
  const MipTexture& tex = *t.texture;
  const float lod_bias = settings_.lod_bias;
  for (int y = y_min; y <= y_max; ++y) {
    // The span of x where all three edges are >= 0.
    double lo = x_min, hi = x_max;
    bool empty = false;
    for (int i = 0; i < 3; ++i) {
      const double c = e0[i] + ey[i] * y;  // edge = ex x + c
      if (ex[i] > 0) {
        lo = std::max(lo, -c / ex[i]);
      } else if (ex[i] < 0) {
        hi = std::min(hi, -c / ex[i]);
      } else if (c < 0) {
        empty = true;
      }
    }
    if (empty) continue;
    const int xa = static_cast<int>(std::ceil(lo)), xb = static_cast<int>(std::floor(hi));
    if (xa > xb) continue;
    float* color = color_.ptr<float>(y);
    float* depth = inverse_depth_.ptr<float>(y);
    const double dy = y - sy[0];
    for (int x = xa; x <= xb; ++x) {
      const double dx = x - sx[0];
      const double qq = q[0] + qx * dx + qy * dy;
      const auto inv_z = static_cast<float>(qq);
      if (depth_test && inv_z <= depth[x]) continue;
      const double inv_q = 1.0 / qq;
      const double u = (uq[0] + ux * dx + uy * dy) * inv_q;
      const double v = (vq[0] + vx * dx + vy * dy) * inv_q;
      const double dudx = (ux - u * qx) * inv_q, dvdx = (vx - v * qx) * inv_q;
      const double dudy = (uy - u * qy) * inv_q, dvdy = (vy - v * qy) * inv_q;
      const double rho2 = std::max(dudx * dudx + dvdx * dvdx, dudy * dudy + dvdy * dvdy);
      const float lod = 0.5f * std::log2(static_cast<float>(rho2) + 1e-12f) + lod_bias;
      color[x] = t.shade * tex.sample(static_cast<float>(u), static_cast<float>(v), lod);
      depth[x] = inv_z;
    }
  }
}

void Rasterizer::finish(const Eigen::Matrix3d& R_wc) {
  // World "up" component of each pixel's ray decides sky brightness; haze blends by depth.
  const Eigen::Matrix3d M = R_wc * camera_.K().inverse();
  const auto haze = static_cast<float>(settings_.haze_gray);
  const auto zenith = static_cast<float>(settings_.sky_zenith_gray);
  const auto inv_fog = static_cast<float>(1.0 / settings_.fog_distance);
  for (int y = 0; y < camera_.height; ++y) {
    float* color = color_.ptr<float>(y);
    const float* depth = inverse_depth_.ptr<float>(y);
    for (int x = 0; x < camera_.width; ++x) {
      if (depth[x] > 0.f) {
        const float f = std::exp(-inv_fog / depth[x]);
        color[x] = f * color[x] + (1.f - f) * haze;
      } else {
        const Eigen::Vector3d ray = M * Eigen::Vector3d(x, y, 1.0);
        const double up = -ray.y() / ray.norm();
        color[x] = up > 0 ? haze + (zenith - haze) * static_cast<float>(std::sqrt(up)) : haze;
      }
    }
  }
}

}  // namespace hgi::sim
