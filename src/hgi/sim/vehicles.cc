#include "hgi/sim/vehicles.h"

#include <algorithm>
#include <cmath>

#include "hgi/sim/random.h"
#include "hgi/sim/world.h"

namespace hgi::sim {

namespace {
constexpr std::uint64_t kParkedStream = 201;
constexpr std::uint64_t kOncomingStream = 202;
constexpr double kPassedBehind = 15.0;  // an oncoming car is dropped this far behind, metres
constexpr float kSideU = 0.5f;          // car atlas: side view in u < 0.5
// Car proportions: the body's share of the height, the cabin's length and width shares and
// how far it sits back from the middle; the cabin's windows end at this v of the side view.
constexpr double kBodyShare = 0.6;
constexpr double kCabinLength = 0.55;
constexpr double kCabinWidth = 0.9;
constexpr double kCabinSetBack = 0.08;
constexpr float kCabinBottomV = 0.4f;
// A patch of plain body paint in the car atlas, for the roof.
constexpr UvRect kRoofUv{0.42f, 0.0f, 0.48f, 0.06f};
}  // namespace

VehiclePlan::VehiclePlan(const World& world, const std::vector<geometry::SE3>& poses,
                         const std::vector<double>& times, const VehicleSettings& settings,
                         double camera_height, std::uint64_t seed)
    : world_(world),
      settings_(settings),
      camera_height_(camera_height),
      seed_(seed),
      times_(times) {
  for (const auto& p : poses) positions_.push_back(p.translation());
  arc_.assign(positions_.size(), 0.0);
  for (std::size_t i = 1; i < positions_.size(); ++i)
    arc_[i] = arc_[i - 1] + (positions_[i] - positions_[i - 1]).norm();
  if (!settings.enabled) return;

  const auto& slots = world.parkingSlots();
  visit_starts_.assign(slots.size(), {});
  std::vector<int> last_seen(slots.size(), -2);
  for (std::size_t f = 0; f < positions_.size(); ++f) {
    const auto frame = static_cast<int>(f);
    world.forEachSlotNear(positions_[f], settings.visit_range, [&](int id) {
      const auto s = static_cast<std::size_t>(id);
      if (GroundDistance(slots[s].position, positions_[f]) > settings.visit_range) return;
      if (last_seen[s] != frame - 1) {
        visit_starts_[s].push_back(frame);
        ++total_visits_;
      }
      last_seen[s] = frame;
    });
  }

  // Oncoming cars: a Poisson process in time, spawned ahead of the camera along its path.
  Rng rng(DeriveSeed(seed, kOncomingStream));
  if (settings.moving_rate > 0 && !times_.empty()) {
    const int textures = static_cast<int>(world.carTextures().size());
    for (double t = times_.front() - std::log(1.0 - rng.uniform()) / settings.moving_rate;
         t < times_.back(); t -= std::log(1.0 - rng.uniform()) / settings.moving_rate) {
      const auto it = std::lower_bound(times_.begin(), times_.end(), t);
      const auto f = static_cast<std::size_t>(it - times_.begin());
      oncoming_.push_back(
          {t, arc_[std::min(f, arc_.size() - 1)] + settings.spawn_ahead,
           world.carTextures()[static_cast<std::size_t>(rng.integer(0, textures - 1))]});
    }
  }
}

Eigen::Vector3d VehiclePlan::pathPoint(double arc, Eigen::Vector3d* tangent) const {
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), arc);
  std::size_t i = it == arc_.begin() ? 0 : static_cast<std::size_t>(it - arc_.begin()) - 1;
  i = std::min(i, positions_.size() - 2);
  // Skip frames where the camera stood still, so the tangent is defined.
  std::size_t j = i + 1;
  while (j + 1 < positions_.size() && arc_[j] - arc_[i] < 1e-6) ++j;
  const double span = std::max(1e-9, arc_[j] - arc_[i]);
  const double t = std::clamp((arc - arc_[i]) / span, 0.0, 1.0);
  Eigen::Vector3d d = positions_[j] - positions_[i];
  d.y() = 0;
  *tangent = d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d(0, 0, 1);
  return positions_[i] + t * (positions_[j] - positions_[i]);
}

void VehiclePlan::addCar(const Eigen::Vector3d& base, const Eigen::Vector3d& forward, int texture,
                         std::vector<Triangle>* out) const {
  // A body box with wheels and a shorter cabin box with the windows on top of it.
  const Lighting& light = world_.settings().lighting;
  const double body_h = settings_.height * kBodyShare;
  BoxUv body;
  body.left = UvRect{0.f, kCabinBottomV, kSideU, 1.f};
  body.right = body.left;
  body.front = UvRect{kSideU, 0.25f, 1.f, 0.5f};
  body.back = UvRect{kSideU, 0.75f, 1.f, 1.f};
  body.top = kRoofUv;
  AddBox(base, forward, settings_.length, settings_.width, body_h, body, texture, light, out);
  BoxUv cabin;
  cabin.left = UvRect{0.f, 0.f, kSideU, kCabinBottomV};
  cabin.right = cabin.left;
  cabin.front = UvRect{kSideU, 0.f, 1.f, 0.25f};
  cabin.back = UvRect{kSideU, 0.5f, 1.f, 0.75f};
  cabin.top = kRoofUv;
  const Eigen::Vector3d cabin_base =
      base - kDown * body_h - forward.normalized() * (settings_.length * kCabinSetBack);
  AddBox(cabin_base, forward, settings_.length * kCabinLength, settings_.width * kCabinWidth,
         settings_.height - body_h, cabin, texture, light, out);
}

void VehiclePlan::addTriangles(int frame, std::vector<Triangle>* out) const {
  if (!settings_.enabled || positions_.empty()) return;
  const auto f = static_cast<std::size_t>(frame);
  const Eigen::Vector3d& cam = positions_[f];
  const auto& slots = world_.parkingSlots();
  const auto& textures = world_.carTextures();
  world_.forEachSlotNear(cam, settings_.visit_range, [&](int id) {
    const auto s = static_cast<std::size_t>(id);
    if (GroundDistance(slots[s].position, cam) > settings_.visit_range) return;
    const auto& starts = visit_starts_[s];
    const auto visit = static_cast<std::uint64_t>(
        std::upper_bound(starts.begin(), starts.end(), frame) - starts.begin());
    const std::uint64_t key = DeriveSeed(seed_, kParkedStream, (s << 16) ^ visit);
    Rng rng(key);
    if (!rng.chance(settings_.parked_probability)) return;
    const int texture =
        textures[static_cast<std::size_t>(rng.integer(0, static_cast<int>(textures.size()) - 1))];
    const double yaw = rng.uniform(-settings_.jitter_yaw, settings_.jitter_yaw);
    const Eigen::Vector3d fwd = Eigen::AngleAxisd(yaw, kDown) * slots[s].forward;
    const Eigen::Vector3d base =
        slots[s].position + fwd * rng.uniform(-settings_.jitter_along, settings_.jitter_along);
    addCar(base, fwd, texture, out);
  });
  const double t = times_[f];
  for (const auto& car : oncoming_) {
    if (car.spawn_time > t) break;
    const double arc = car.spawn_arc - settings_.moving_speed * (t - car.spawn_time);
    if (arc < arc_[f] - kPassedBehind || arc < 0 || arc > arc_.back()) continue;
    Eigen::Vector3d tangent;
    const Eigen::Vector3d p = pathPoint(arc, &tangent);
    const Eigen::Vector3d right = kDown.cross(tangent);
    addCar(p + right * settings_.moving_lateral + kDown * camera_height_, -tangent, car.texture,
           out);
  }
}

}  // namespace hgi::sim
