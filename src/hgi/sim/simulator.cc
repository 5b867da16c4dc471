#include "hgi/sim/simulator.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "hgi/sim/spatial_grid.h"
#include "hgi/util/error.h"

namespace hgi::sim {

namespace {
constexpr std::uint64_t kVehicleStream = 301;
constexpr std::uint64_t kAppearanceStream = 302;
constexpr int kCanvasMargin = 2;  // pixels beyond the undistorted image border
}  // namespace

std::vector<bool> FindRevisits(const std::vector<Eigen::Vector3d>& positions, double radius,
                               int min_gap, double min_travel) {
  std::vector<double> arc(positions.size(), 0);
  for (std::size_t i = 1; i < positions.size(); ++i)
    arc[i] = arc[i - 1] + (positions[i] - positions[i - 1]).norm();
  SpatialGrid grid(radius);
  for (std::size_t i = 0; i < positions.size(); ++i) grid.insert(positions[i], static_cast<int>(i));
  std::vector<bool> revisit(positions.size(), false);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    grid.forEachNear(positions[i], radius, [&](int id) {
      const auto j = static_cast<std::size_t>(id);
      if (j + static_cast<std::size_t>(min_gap) < i && arc[i] - arc[j] >= min_travel &&
          (positions[i] - positions[j]).norm() < radius)
        revisit[i] = true;
    });
  }
  return revisit;
}

Simulator::Simulator(const io::Trajectory& trajectory, const geometry::PinholeCamera& camera,
                     const SimSettings& settings)
    : settings_(settings), camera_(camera), canvas_(camera.undistorted()) {
  if (trajectory.empty()) throw InputError("", "sim: the trajectory has no poses");
  if (!camera.valid()) throw InputError("", "sim: invalid camera " + camera.describe());
  computeOffsets(trajectory);
  std::vector<Eigen::Vector3d> path = trajectory.positions();
  const std::vector<std::vector<Eigen::Vector3d>> keep_clear{path, ground_truth_.positions()};
  world_ = std::make_unique<World>(World::Build(path, keep_clear, settings.world, settings.textures,
                                                settings.seed, settings.threads));
  std::vector<geometry::SE3> poses;
  std::vector<double> times;
  for (const auto& p : ground_truth_.poses) {
    poses.push_back(p.pose);
    times.push_back(p.timestamp);
  }
  vehicles_ = std::make_unique<VehiclePlan>(*world_, poses, times, settings.vehicles,
                                            settings.world.camera_height,
                                            DeriveSeed(settings.seed, kVehicleStream));
  appearance_ = std::make_unique<Appearance>(settings.appearance, camera,
                                             DeriveSeed(settings.seed, kAppearanceStream));
  prepareDistortion();
}

void Simulator::computeOffsets(const io::Trajectory& trajectory) {
  ground_truth_ = trajectory;
  offsets_.assign(trajectory.size(), 0.0);
  if (settings_.lateral_offset == 0.0) return;
  const std::vector<bool> revisit =
      FindRevisits(trajectory.positions(), settings_.revisit_radius, settings_.revisit_min_gap,
                   settings_.revisit_min_travel);
  // A moving average of the revisit flag, so the camera drifts sideways instead of jumping.
  const int n = static_cast<int>(revisit.size());
  const int ramp = std::max(1, settings_.offset_ramp_frames);
  for (int i = 0; i < n; ++i) {
    int count = 0, total = 0;
    for (int k = std::max(0, i - ramp); k <= std::min(n - 1, i + ramp); ++k, ++total)
      count += revisit[static_cast<std::size_t>(k)] ? 1 : 0;
    const double share = static_cast<double>(count) / total;
    offsets_[static_cast<std::size_t>(i)] = settings_.lateral_offset * share;
    auto& pose = ground_truth_.poses[static_cast<std::size_t>(i)].pose;
    pose.translation() +=
        pose.rotation() * Eigen::Vector3d(offsets_[static_cast<std::size_t>(i)], 0, 0);
  }
}

void Simulator::prepareDistortion() {
  if (!camera_.hasDistortion()) return;
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(camera_.width) * camera_.height);
  for (int y = 0; y < camera_.height; ++y)
    for (int x = 0; x < camera_.width; ++x)
      pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
  const std::vector<cv::Point2f> ideal = camera_.undistortPoints(pixels);
  float x0 = 0, y0 = 0, x1 = static_cast<float>(camera_.width - 1),
        y1 = static_cast<float>(camera_.height - 1);
  for (const auto& p : ideal) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  const int left = static_cast<int>(std::ceil(-x0)) + kCanvasMargin;
  const int top = static_cast<int>(std::ceil(-y0)) + kCanvasMargin;
  canvas_.width = left + static_cast<int>(std::ceil(x1)) + 1 + kCanvasMargin;
  canvas_.height = top + static_cast<int>(std::ceil(y1)) + 1 + kCanvasMargin;
  canvas_.cx = camera_.cx + left;
  canvas_.cy = camera_.cy + top;
  map_x_.create(camera_.height, camera_.width, CV_32F);
  map_y_.create(camera_.height, camera_.width, CV_32F);
  for (int y = 0; y < camera_.height; ++y)
    for (int x = 0; x < camera_.width; ++x) {
      const auto& p = ideal[static_cast<std::size_t>(y) * camera_.width + x];
      map_x_.at<float>(y, x) = p.x + static_cast<float>(left);
      map_y_.at<float>(y, x) = p.y + static_cast<float>(top);
    }
}

std::unique_ptr<RenderContext> Simulator::makeContext() const {
  return std::make_unique<RenderContext>(canvas_, settings_.raster);
}

cv::Mat Simulator::render(std::size_t frame, RenderContext* context) const {
  const auto& stamped = ground_truth_.poses.at(frame);
  context->vehicles.clear();
  vehicles_->addTriangles(static_cast<int>(frame), &context->vehicles);
  const cv::Mat& linear = context->rasterizer.render(*world_, context->vehicles, stamped.pose);
  if (!camera_.hasDistortion())
    return appearance_->apply(linear, static_cast<int>(frame), stamped.timestamp);
  cv::Mat distorted;
  cv::remap(linear, distorted, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return appearance_->apply(distorted, static_cast<int>(frame), stamped.timestamp);
}

}  // namespace hgi::sim
