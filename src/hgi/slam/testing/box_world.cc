#include "hgi/slam/testing/box_world.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hgi/io/kitti_calib.h"
#include "hgi/io/trajectory.h"

namespace hgi::slam::testing {

namespace {

constexpr int kMinMipSize = 16;

cv::Mat RandomTexture(int size, int shapes, cv::RNG& rng) {
  cv::Mat t(size, size, CV_8U, cv::Scalar(128));
  for (int i = 0; i < shapes; ++i) {
    const cv::Point p(rng.uniform(0, size), rng.uniform(0, size));
    // Mostly small shapes, some large: corners at every pyramid level.
    const int r = rng.uniform(0, 4) == 0 ? rng.uniform(20, 80) : rng.uniform(4, 20);
    const cv::Scalar c(rng.uniform(0, 256));
    if (i % 2)
      cv::rectangle(t, p, p + cv::Point(r, rng.uniform(4, r + 4)), c, cv::FILLED);
    else
      cv::circle(t, p, r / 2 + 2, c, cv::FILLED);
  }
  cv::GaussianBlur(t, t, cv::Size(5, 5), 1.0);
  return t;
}

// Ray-box exit: parameter t and the wall (axis * 2 + (positive side ? 1 : 0)).
bool ExitWall(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const BoxWorldSettings& s,
              double* t_hit, int* wall) {
  double best = std::numeric_limits<double>::infinity();
  int best_wall = -1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 1e-12) {
      const double t = (s.max_corner[a] - o[a]) / d[a];
      if (t < best) best = t, best_wall = 2 * a + 1;
    } else if (d[a] < -1e-12) {
      const double t = (s.min_corner[a] - o[a]) / d[a];
      if (t < best) best = t, best_wall = 2 * a;
    }
  }
  if (best_wall < 0 || best <= 0) return false;
  *t_hit = best;
  *wall = best_wall;
  return true;
}

float SampleWrapped(const cv::Mat& img, double x, double y) {
  const int n = img.cols;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  const int x0 = ((static_cast<int>(fx) % n) + n) % n, y0 = ((static_cast<int>(fy) % n) + n) % n;
  const int x1 = (x0 + 1) % n, y1 = (y0 + 1) % n;
  const std::uint8_t* r0 = img.ptr<std::uint8_t>(y0);
  const std::uint8_t* r1 = img.ptr<std::uint8_t>(y1);
  return static_cast<float>((1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x1]) +
                            ay * ((1 - ax) * r1[x0] + ax * r1[x1]));
}

}  // namespace

BoxWorld::BoxWorld(BoxWorldSettings settings) : settings_(settings) {
  cv::RNG rng(settings_.seed);
  for (auto& levels : mipmaps_) {
    levels.push_back(RandomTexture(settings_.texture_size, settings_.shapes, rng));
    while (levels.back().cols / 2 >= kMinMipSize) {
      cv::Mat next;
      cv::pyrDown(levels.back(), next);
      levels.push_back(next);
    }
  }
}

cv::Mat BoxWorld::render(const geometry::PinholeCamera& camera, const geometry::SE3& T_wc) const {
  cv::Mat image(camera.height, camera.width, CV_8U);
  const Eigen::Matrix3d R = T_wc.rotationMatrix();
  const Eigen::Vector3d o = T_wc.translation();
  const double focal = 0.5 * (camera.fx + camera.fy);
  for (int v = 0; v < camera.height; ++v) {
    auto* row = image.ptr<std::uint8_t>(v);
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d d =
          R * Eigen::Vector3d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
      double t = 0;
      int wall = 0;
      if (!ExitWall(o, d, settings_, &t, &wall)) {
        row[u] = 0;
        continue;
      }
      const int axis = wall / 2;
      const Eigen::Vector3d hit = o + t * d;
      const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
      // Texture footprint of one pixel, from distance and incidence, picks the mip level.
      const double cos_incidence = std::abs(d[axis]) / d.norm();
      const double footprint =
          t * d.norm() / (focal * std::max(cos_incidence, 0.05)) / settings_.texel_size;
      const auto& levels = mipmaps_[static_cast<std::size_t>(wall)];
      const int level =
          std::clamp(static_cast<int>(std::floor(std::log2(std::max(footprint, 1.0)))), 0,
                     static_cast<int>(levels.size()) - 1);
      const double scale = 1.0 / (settings_.texel_size * std::pow(2.0, level));
      const float value =
          SampleWrapped(levels[static_cast<std::size_t>(level)], hit[ua] * scale, hit[va] * scale);
      row[u] = cv::saturate_cast<std::uint8_t>(value);
    }
  }
  return image;
}

double BoxWorld::depth(const geometry::PinholeCamera& camera, const geometry::SE3& T_wc, double u,
                       double v) const {
  const Eigen::Vector3d d_c((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
  double t = 0;
  int wall = 0;
  if (!ExitWall(T_wc.translation(), T_wc.rotationMatrix() * d_c, settings_, &t, &wall)) return -1;
  return t;  // d_c has z = 1, so the ray parameter is the depth
}

geometry::PinholeCamera TestCamera(int width, int height) {
  geometry::PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width;  // 90 degrees horizontally
  c.cx = 0.5 * width - 0.5;
  c.cy = 0.5 * height - 0.5;
  return c;
}

std::vector<geometry::SE3> ForwardTrajectory(int frames, double step, double z0) {
  std::vector<geometry::SE3> poses;
  for (int k = 0; k < frames; ++k) {
    const double s = k * step;
    const Eigen::Vector3d position(1.2 * std::sin(0.08 * s), 0.3 * std::sin(0.05 * s), z0 + s);
    const double yaw = 0.15 * std::sin(0.06 * s), pitch = 0.03 * std::sin(0.11 * s);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    poses.emplace_back(R, position);
  }
  return poses;
}

std::string WriteKittiSequence(const std::string& root, const BoxWorld& world,
                               const geometry::PinholeCamera& camera,
                               const std::vector<geometry::SE3>& poses) {
  namespace fs = std::filesystem;
  const fs::path sequence = fs::path(root) / "sequences" / "00";
  fs::create_directories(sequence / "image_0");
  fs::create_directories(fs::path(root) / "poses");
  io::Trajectory gt;
  gt.has_timestamps = false;
  std::vector<double> times;
  constexpr double kKittiRate = 10.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu.png", i);
    cv::imwrite((sequence / "image_0" / name).string(), world.render(camera, poses[i]));
    times.push_back(static_cast<double>(i) / kKittiRate);
    gt.poses.push_back({static_cast<double>(i), poses[i]});
  }
  FILE* f = std::fopen((sequence / "times.txt").c_str(), "w");
  for (double t : times) std::fprintf(f, "%e\n", t);
  std::fclose(f);
  io::WriteKittiCalibration((sequence / "calib.txt").string(), camera, 0.0);
  io::WriteKittiPoses((fs::path(root) / "poses" / "00.txt").string(), gt);
  return sequence.string();
}

}  // namespace hgi::slam::testing
