#include "hgi/sim/world.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <thread>

#include "hgi/sim/random.h"

namespace hgi::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTinyLength = 1e-6;
// Random-stream domains: each kind of object draws from its own stream.
enum Domain : std::uint64_t {
  kChunkStream = 1,
  kFacadeStream,
  kSideWallStream,
  kRoadStream,
  kSidewalkStream,
  kSignStream,
  kCarStream,
  kPoleStream,
};
// The path is extended straight beyond its ends so the first and last frames look down a
// street, not at the end of the world.
constexpr double kExtendBefore = 20.0;
constexpr double kExtendAfter = 80.0;
constexpr double kKeepClearCell = 16.0;
constexpr double kFootprintCell = 32.0;
constexpr double kFootprintQuery = 40.0;  // > half the largest footprint diagonal
constexpr double kFootprintMargin = 0.2;
constexpr double kMinBuildingWidth = 5.0;
constexpr double kLotStepOnFailure = 3.0;
constexpr int kSidewalkVariants = 2;
constexpr int kSidewalkLayer = 0;  // painted first
constexpr int kRoadLayer = 1;      // painted over every sidewalk
constexpr double kSideWallPeriodTexels = 256.0;
constexpr double kSignPlateOffset = 0.02;  // in front of the pole, metres

Eigen::Vector3d Horizontal(Eigen::Vector3d v) {
  v.y() = 0;
  const double n = v.norm();
  return n > kTinyLength ? Eigen::Vector3d(v / n) : Eigen::Vector3d(0, 0, 1);
}
Eigen::Vector3d RightOf(const Eigen::Vector3d& forward) { return kDown.cross(forward); }

struct Sample {
  Eigen::Vector3d road = Eigen::Vector3d::Zero();      ///< road surface point under the path
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitZ();  ///< horizontal unit
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();    ///< horizontal unit, camera x
  double arc = 0;
  double ground_arc = 0;  ///< path length in the ground plane, metres
  double path_y = 0;      ///< road height under the path, before passes share a road
  double curvature = 0;   ///< 1/m, positive turning right
};

std::vector<Sample> Resample(const std::vector<Eigen::Vector3d>& path, double spacing,
                             double camera_height, double max_grade) {
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : path)
    if (pts.empty() || (p - pts.back()).norm() > kTinyLength) pts.push_back(p);
  std::vector<Sample> out;
  if (pts.size() < 2) return out;
  // Straight extensions before the start and after the end.
  const Eigen::Vector3d t0 = Horizontal(pts[1] - pts[0]);
  const Eigen::Vector3d t1 = Horizontal(pts.back() - pts[pts.size() - 2]);
  std::vector<Eigen::Vector3d> ext{pts.front() - t0 * kExtendBefore};
  ext.insert(ext.end(), pts.begin(), pts.end());
  ext.push_back(pts.back() + t1 * kExtendAfter);
  std::vector<double> arc(ext.size(), 0);
  for (std::size_t i = 1; i < ext.size(); ++i) arc[i] = arc[i - 1] + (ext[i] - ext[i - 1]).norm();
  std::size_t seg = 0;
  for (double s = 0; s <= arc.back(); s += spacing) {
    while (seg + 2 < ext.size() && arc[seg + 1] < s) ++seg;
    const double len = arc[seg + 1] - arc[seg];
    const double t = len > 0 ? (s - arc[seg]) / len : 0;
    Sample smp;
    smp.road = ext[seg] + t * (ext[seg + 1] - ext[seg]) + kDown * camera_height;
    smp.arc = s - kExtendBefore;
    out.push_back(smp);
  }
  for (std::size_t k = 1; k < out.size(); ++k)
    out[k].ground_arc = out[k - 1].ground_arc + GroundDistance(out[k].road, out[k - 1].road);
  // No road is steeper than max_grade: where the path climbs faster, the road stays below
  // it (the lower envelope of slope max_grade, a forward and a backward pass; y is down).
  for (std::size_t k = 1; k < out.size(); ++k)
    out[k].road.y() =
        std::max(out[k].road.y(),
                 out[k - 1].road.y() - max_grade * (out[k].ground_arc - out[k - 1].ground_arc));
  for (std::size_t k = out.size() - 1; k-- > 0;)
    out[k].road.y() =
        std::max(out[k].road.y(),
                 out[k + 1].road.y() - max_grade * (out[k + 1].ground_arc - out[k].ground_arc));
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].path_y = out[k].road.y();
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(out.size() - 1, k + 1);
    out[k].tangent = Horizontal(out[b].road - out[a].road);
    out[k].right = RightOf(out[k].tangent);
  }
  for (std::size_t k = 1; k + 1 < out.size(); ++k) {
    const auto heading = [](const Eigen::Vector3d& t) { return std::atan2(t.x(), t.z()); };
    double d = heading(out[k + 1].tangent) - heading(out[k - 1].tangent);
    while (d > kPi) d -= 2 * kPi;
    while (d < -kPi) d += 2 * kPi;
    out[k].curvature = d / (out[k + 1].arc - out[k - 1].arc);
  }
  return out;
}

}  // namespace

double Footprint::distance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d along = Horizontal(b - a);
  const double length = GroundDistance(a, b);
  Eigen::Vector3d rel = p - a;
  rel.y() = 0;
  const double u = rel.dot(along), v = rel.dot(outward);
  const double du = std::max({0.0, -u, u - length});
  const double dv = std::max({0.0, -v, v - depth});
  return std::sqrt(du * du + dv * dv);
}

double Footprint::distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const {
  // In the rectangle's frame [0, length] x [0, depth]: zero if the segment crosses it
  // (Liang-Barsky clipping), else the nearest of segment ends and rectangle corners.
  const Eigen::Vector3d along = Horizontal(b - a);
  const double length = GroundDistance(a, b);
  const auto local = [&](const Eigen::Vector3d& x) {
    Eigen::Vector3d rel = x - a;
    rel.y() = 0;
    return Eigen::Vector2d(rel.dot(along), rel.dot(outward));
  };
  const Eigen::Vector2d p0 = local(p), d = local(q) - p0;
  double t0 = 0, t1 = 1;
  bool crosses = true;
  const double lo[2] = {0, 0}, hi[2] = {length, depth};
  for (int k = 0; k < 2 && crosses; ++k) {
    if (std::abs(d[k]) < kTinyLength) {
      crosses = p0[k] >= lo[k] && p0[k] <= hi[k];
      continue;
    }
    double ta = (lo[k] - p0[k]) / d[k], tb = (hi[k] - p0[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    crosses = t0 <= t1;
  }
  if (crosses) return 0;
  double best = std::min(distance(p), distance(q));
  const double seg2 = d.squaredNorm();
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(0, 0), Eigen::Vector2d(length, 0),
                                   Eigen::Vector2d(length, depth), Eigen::Vector2d(0, depth)}) {
    const double t = seg2 > 0 ? std::clamp((c - p0).dot(d) / seg2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p0 + t * d - c).norm());
  }
  return best;
}

bool Footprint::overlaps(const Footprint& o, double margin) const {
  // Separating axis test of two rectangles in the ground plane.
  const auto corners = [](const Footprint& f) {
    return std::array<Eigen::Vector3d, 4>{f.a, f.b, f.b + f.outward * f.depth,
                                          f.a + f.outward * f.depth};
  };
  const auto ca = corners(*this), cb = corners(o);
  const std::array<Eigen::Vector3d, 4> axes{Horizontal(b - a), outward, Horizontal(o.b - o.a),
                                            o.outward};
  for (const auto& axis : axes) {
    double a0 = std::numeric_limits<double>::max(), a1 = -a0, b0 = a0, b1 = -a0;
    for (const auto& c : ca) {
      const double d = c.x() * axis.x() + c.z() * axis.z();
      a0 = std::min(a0, d);
      a1 = std::max(a1, d);
    }
    for (const auto& c : cb) {
      const double d = c.x() * axis.x() + c.z() * axis.z();
      b0 = std::min(b0, d);
      b1 = std::max(b1, d);
    }
    if (a1 + margin <= b0 || b1 + margin <= a0) return false;
  }
  return true;
}

/// Builds one World; holds the intermediate state of the construction.
class WorldBuilder {
 public:
  WorldBuilder(World* world, const TextureSettings& ts, std::uint64_t seed)
      : w_(*world),
        s_(world->settings_),
        ts_(ts),
        seed_(seed),
        keep_(kKeepClearCell),
        roads_(s_.cover_radius),
        footprints_(kFootprintCell) {}

  void run(const std::vector<Eigen::Vector3d>& path,
           const std::vector<std::vector<Eigen::Vector3d>>& keep_clear, int threads) {
    samples_ = Resample(path, s_.sample_spacing, s_.camera_height, s_.max_grade);
    for (const auto& line : keep_clear)
      for (std::size_t i = 0; i < line.size(); ++i)
        addKeepClear(line[i], line[i + 1 < line.size() ? i + 1 : i]);
    for (std::size_t k = 0; k < samples_.size(); ++k)
      addKeepClear(samples_[k].road, samples_[k + 1 < samples_.size() ? k + 1 : k].road);
    reservePools();
    for (const auto& [k0, k1] : findChunks()) buildChunk(k0, k1);
    buildFacades();
    generateTextures(threads);
    w_.indexTriangles();
  }

 private:
  /// A segment of a keep-clear polyline, indexed by its midpoint.
  void addKeepClear(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    keep_.insert((p + q) / 2, static_cast<int>(keep_segments_.size()));
    keep_segments_.emplace_back(p, q);
    keep_reach_ = std::max(keep_reach_, GroundDistance(p, q) / 2);
  }

  static double SegmentDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& p,
                                const Eigen::Vector3d& q) {
    Eigen::Vector2d d(q.x() - p.x(), q.z() - p.z()), r(x.x() - p.x(), x.z() - p.z());
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp(r.dot(d) / len2, 0.0, 1.0) : 0.0;
    return (r - t * d).norm();
  }

  bool ClearOf(const Eigen::Vector3d& x, double radius) const {
    bool clear = true;
    keep_.forEachNear(x, radius + keep_reach_, [&](int id) {
      const auto& [p, q] = keep_segments_[static_cast<std::size_t>(id)];
      if (SegmentDistance(x, p, q) < radius) clear = false;
    });
    return clear;
  }

  bool FootprintFits(const Footprint& f) const {
    const Eigen::Vector3d c = f.centre();
    bool ok = true;
    keep_.forEachNear(c, kFootprintQuery + s_.clearance + keep_reach_, [&](int id) {
      const auto& [p, q] = keep_segments_[static_cast<std::size_t>(id)];
      if (ok && f.distance(p, q) < s_.clearance) ok = false;
    });
    if (!ok) return false;
    footprints_.forEachNear(c, kFootprintQuery, [&](int id) {
      if (ok && w_.buildings_[static_cast<std::size_t>(id)].footprint.overlaps(f, kFootprintMargin))
        ok = false;
    });
    return ok;
  }

  /// True when p lies on the road band of another stretch (a crossing or joining street).
  bool OnOtherRoad(const Eigen::Vector3d& p, double arc) const {
    bool on = false;
    const double reach = s_.road_half_width + s_.object_clearance;
    roads_.forEachNear(p, reach, [&](int id) {
      const Sample& other = samples_[static_cast<std::size_t>(id)];
      if (std::abs(other.arc - arc) > s_.cover_exclusion && GroundDistance(other.road, p) < reach)
        on = true;
    });
    return on;
  }

  void reservePools() {
    TextureBank& bank = w_.textures_;
    road_tex_ = bank.reserve(s_.road_variants);
    for (int i = 0; i < s_.road_variants; ++i)
      jobs_.push_back({road_tex_ + i, [this, i] {
                         return MakeRoadTexture(ts_, 2 * s_.road_half_width, s_.road_period,
                                                s_.parking_lane_width,
                                                DeriveSeed(seed_, kRoadStream, i));
                       }});
    sidewalk_tex_ = bank.reserve(kSidewalkVariants);
    for (int i = 0; i < kSidewalkVariants; ++i)
      jobs_.push_back({sidewalk_tex_ + i, [this, i] {
                         return MakeSidewalkTexture(ts_, s_.sidewalk_width, s_.sidewalk_period,
                                                    DeriveSeed(seed_, kSidewalkStream, i));
                       }});
    side_tex_ = bank.reserve(s_.side_wall_variants);
    for (int i = 0; i < s_.side_wall_variants; ++i)
      jobs_.push_back({side_tex_ + i, [this, i] {
                         return MakeSideWallTexture(ts_, DeriveSeed(seed_, kSideWallStream, i));
                       }});
    sign_tex_ = bank.reserve(s_.sign_variants);
    for (int i = 0; i < s_.sign_variants; ++i)
      jobs_.push_back({sign_tex_ + i, [this, i] {
                         return MakeSignTexture(ts_, DeriveSeed(seed_, kSignStream, i));
                       }});
    const int cars = bank.reserve(s_.car_variants);
    for (int i = 0; i < s_.car_variants; ++i) {
      w_.car_textures_.push_back(cars + i);
      jobs_.push_back(
          {cars + i, [this, i] { return MakeCarTexture(ts_, DeriveSeed(seed_, kCarStream, i)); }});
    }
    pole_tex_ = bank.reserve(1);
    jobs_.push_back(
        {pole_tex_, [this] { return MakePoleTexture(DeriveSeed(seed_, kPoleStream)); }});
  }

  /// Runs of samples whose road does not exist yet, each widened by one sample at both ends
  /// so it joins the road it leaves or meets.
  std::vector<std::pair<std::size_t, std::size_t>> findChunks() {
    std::vector<bool> covered(samples_.size(), false);
    // Ground-truth heights of two passes over one street differ (by a metre in places of
    // KITTI 00, by 4-6 m in 02 and 08): the shared road takes the mean height of every pass
    // over it, lowered where that would bring a pass's camera closer than min_camera_height.
    // Passes more than overpass_clearance apart are different levels (an overpass): each gets
    // its own road. The decision has hysteresis along the path (once apart, passes stay apart
    // until they come within level_exit), so where the height difference wavers about the
    // bound, the road does not alternate between shared and separate from sample to sample.
    std::vector<double> height_sum(samples_.size(), 0.0);
    std::vector<double> lowest(samples_.size(), 0.0);  // largest y: the lowest pass
    std::vector<int> passes(samples_.size(), 1);
    std::vector<int> cover_of(samples_.size(), -1);       // the road sample a covered one reuses
    std::vector<bool> separated(samples_.size(), false);  // a road of its own, at its level
    const double max_drop = s_.camera_height - s_.min_camera_height;
    bool apart = false;  // the previous sample revisited a street and got a road of its own
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const Sample& smp = samples_[k];
      height_sum[k] = lowest[k] = smp.road.y();
      double nearest = s_.cover_radius;
      int nearest_id = -1;
      bool revisit = false, other_level = false;
      std::vector<std::size_t>& shared = shared_candidates_;
      shared.clear();
      const double limit = apart ? s_.level_exit : s_.overpass_clearance;
      roads_.forEachNear(smp.road, s_.cover_radius, [&](int id) {
        const Sample& other = samples_[static_cast<std::size_t>(id)];
        const double d = GroundDistance(other.road, smp.road);
        if (std::abs(other.arc - smp.arc) <= s_.cover_exclusion || d >= s_.cover_radius) return;
        const double dy = std::abs(other.road.y() - smp.road.y());
        // A path that climbs steeply (KITTI 08's ground truth rises 9 m in its first 13 m)
        // comes back over its own road within cover_exclusion of ground: the same road
        // going up, not a revisit.
        if (std::abs(other.ground_arc - smp.ground_arc) <= s_.cover_exclusion) return;
        revisit = true;
        if (dy > limit) {
          other_level = true;
          return;
        }
        shared.push_back(static_cast<std::size_t>(id));
        if (d < nearest) {
          nearest = d;
          nearest_id = id;
        }
      });
      covered[k] = nearest_id >= 0;
      apart = revisit && !covered[k];
      if (covered[k]) {
        const auto n = static_cast<std::size_t>(nearest_id);
        cover_of[k] = nearest_id;
        height_sum[n] += smp.road.y();
        lowest[n] = std::max(lowest[n], smp.road.y());
        ++passes[n];
        // Where the mean would leave this camera under min_camera_height, every road sample
        // around it is lowered, not only the nearest: a sample the pass skips would stay at
        // the other pass's height, a step of metres in the shared road.
        for (std::size_t c : shared)
          if (smp.road.y() - samples_[c].road.y() > 2 * max_drop)
            lowest[c] = std::max(lowest[c], smp.road.y());
      } else {
        if (other_level) ++w_.separated_samples_;
        separated[k] = other_level;
        roads_.insert(smp.road, static_cast<int>(k));
      }
    }
    for (std::size_t k = 0; k < samples_.size(); ++k)
      if (!covered[k])
        samples_[k].road.y() = std::max(height_sum[k] / passes[k], lowest[k] - max_drop);
    std::vector<std::pair<std::size_t, std::size_t>> chunks;
    std::vector<bool> level_chunk;
    for (std::size_t k = 0; k < samples_.size();) {
      if (covered[k]) {
        ++k;
        continue;
      }
      std::size_t end = k;
      while (end + 1 < samples_.size() && !covered[end + 1]) ++end;
      const std::size_t first = k > 0 ? k - 1 : k;
      const std::size_t last = std::min(samples_.size() - 1, end + 1);
      if (last > first) {
        chunks.emplace_back(first, last);
        level_chunk.push_back(std::any_of(separated.begin() + static_cast<std::ptrdiff_t>(k),
                                          separated.begin() + static_cast<std::ptrdiff_t>(end + 1),
                                          [](bool b) { return b; }));
      }
      k = end + 1;
    }
    rampJunctions(chunks, level_chunk, covered, cover_of);
    if (w_.separated_samples_ > 0) markStacked(covered);
    return chunks;
  }

  /// A street that leaves or meets a shared road at another height than its own pass (the
  /// shared road takes the mean of the passes, lowered for the lower one) would start with a
  /// step there, at the height of the other pass's camera (KITTI 02 frames 1998-2012: a road
  /// edge through the view, 0.01 m under the camera): it ramps to the shared road instead,
  /// at junction_grade. Steps up to road_step_max are joined as they are; a road of another
  /// level (separated) keeps its height.
  void rampJunctions(const std::vector<std::pair<std::size_t, std::size_t>>& chunks,
                     const std::vector<bool>& level_chunk, const std::vector<bool>& covered,
                     const std::vector<int>& cover_of) {
    std::vector<double> offset(samples_.size(), 0.0);
    for (std::size_t c = 0; c < chunks.size(); ++c) {
      if (level_chunk[c]) continue;
      const auto [first, last] = chunks[c];
      for (const auto& [joint, step] : {std::pair<std::size_t, int>{first, 1}, {last, -1}}) {
        if (!covered[joint] || cover_of[joint] < 0) continue;
        const double delta =
            samples_[static_cast<std::size_t>(cover_of[joint])].road.y() - samples_[joint].road.y();
        if (std::abs(delta) <= s_.road_step_max) continue;
        const double length = std::abs(delta) / s_.junction_grade;
        // Held at the shared road's height while its ribbon still overlaps another road
        // (streets that part at a small angle run side by side), then ramped.
        double start = samples_[joint].ground_arc;
        bool beside = true;
        for (std::size_t j = joint; j >= first && j <= last; j += static_cast<std::size_t>(step)) {
          beside = beside && BesideOtherRoad(j, first, last);
          if (beside) start = samples_[j].ground_arc;
          const double along = std::abs(samples_[j].ground_arc - start);
          if (along >= length) break;
          const double o = delta * (1 - along / length);
          if (std::abs(o) > std::abs(offset[j])) offset[j] = o;
          if (j == 0 && step < 0) break;
        }
      }
    }
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      samples_[k].road.y() += offset[k];
      samples_[k].path_y += offset[k];  // the ramp is the road's own climb
    }
  }

  /// True when road sample j's ribbon overlaps the centreline of a road outside [first, last].
  bool BesideOtherRoad(std::size_t j, std::size_t first, std::size_t last) const {
    bool beside = false;
    const double reach = s_.road_half_width + s_.sidewalk_width;
    roads_.forEachNear(samples_[j].road, reach, [&](int id) {
      const auto o = static_cast<std::size_t>(id);
      if ((o < first || o > last) && GroundDistance(samples_[o].road, samples_[j].road) < reach)
        beside = true;
    });
    return beside;
  }

  /// Marks the road samples with a road of another level (height differing by more than
  /// level_clearance) within level_reach: their ribbons are painted below the camera's own.
  void markStacked(const std::vector<bool>& covered) {
    stacked_.assign(samples_.size(), false);
    SpatialGrid built(s_.level_reach);
    for (std::size_t k = 0; k < samples_.size(); ++k)
      if (!covered[k]) built.insert(samples_[k].road, static_cast<int>(k));
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const Sample& smp = samples_[k];
      built.forEachNear(smp.road, s_.level_reach, [&](int id) {
        const Sample& other = samples_[static_cast<std::size_t>(id)];
        if (std::abs(other.road.y() - smp.road.y()) > s_.level_clearance &&
            GroundDistance(other.road, smp.road) < s_.level_reach)
          stacked_[k] = true;
      });
    }
  }
  bool Stacked(std::size_t k) const { return !stacked_.empty() && stacked_[k]; }

  /// The lowest road of another level under or beside a footprint (largest y), or `base`:
  /// a building beside an upper road reaches down to the street below it.
  double LowestStackedRoad(const Footprint& f, double base) const {
    if (stacked_.empty()) return base;
    for (std::size_t k = 0; k < samples_.size(); ++k)
      if (stacked_[k] && samples_[k].road.y() > base &&
          f.distance(samples_[k].road) < s_.level_reach)
        base = samples_[k].road.y();
    return base;
  }

  /// Lateral offset clamped on the inside of a curve so the ribbon does not fold over.
  double Clamp(const Sample& smp, double lateral) const {
    const double k = smp.curvature;
    if (k > 0 && lateral > 0) return std::min(lateral, s_.inner_curve_limit / k);
    if (k < 0 && lateral < 0) return std::max(lateral, s_.inner_curve_limit / k);
    return lateral;
  }
  Eigen::Vector3d At(const Sample& smp, double lateral) const {
    return smp.road + smp.right * Clamp(smp, lateral);
  }

  /// Centreline point, tangent and right at arc length `arc` inside chunk [k0, k1].
  Sample Interpolate(std::size_t k0, std::size_t k1, double arc) const {
    std::size_t k = k0;
    while (k + 1 < k1 && samples_[k + 1].arc < arc) ++k;
    const Sample& a = samples_[k];
    const Sample& b = samples_[k + 1];
    const double t = std::clamp((arc - a.arc) / std::max(kTinyLength, b.arc - a.arc), 0.0, 1.0);
    Sample out = a;
    out.road = a.road + t * (b.road - a.road);
    out.tangent = Horizontal(a.tangent + t * (b.tangent - a.tangent));
    out.right = RightOf(out.tangent);
    out.curvature = a.curvature + t * (b.curvature - a.curvature);
    out.arc = arc;
    return out;
  }

  void AddGroundQuad(const Sample& a, const Sample& b, double lat0, double lat1, float u0, float u1,
                     float va, float vb, int texture, int layer, bool stacked) {
    const Eigen::Vector3f p00 = At(a, lat0).cast<float>(), p01 = At(a, lat1).cast<float>();
    const Eigen::Vector3f p10 = At(b, lat0).cast<float>(), p11 = At(b, lat1).cast<float>();
    const float shade = s_.lighting.shade(-kDown);
    const Eigen::Vector2f t00(u0, va), t01(u1, va), t10(u0, vb), t11(u1, vb);
    w_.triangles_.push_back(
        {{p00, p01, p11}, {t00, t01, t11}, texture, shade, layer, true, stacked});
    w_.triangles_.push_back(
        {{p00, p11, p10}, {t00, t11, t10}, texture, shade, layer, true, stacked});
  }

  void buildChunk(std::size_t k0, std::size_t k1) {
    const int chunk = w_.road_chunks_++;
    Rng rng(DeriveSeed(seed_, kChunkStream, static_cast<std::uint64_t>(chunk)));
    const double R = s_.road_half_width, S = s_.sidewalk_width;
    const int road_tex = road_tex_ + rng.integer(0, s_.road_variants - 1);
    const int walk_tex = sidewalk_tex_ + rng.integer(0, kSidewalkVariants - 1);
    const double phase = rng.uniform(0, s_.road_period);
    for (std::size_t k = k0; k < k1; ++k) {
      const Sample& a = samples_[k];
      const Sample& b = samples_[k + 1];
      const auto rv = [&](const Sample& smp) {
        return static_cast<float>((smp.arc + phase) / s_.road_period);
      };
      const auto wv = [&](const Sample& smp) {
        return static_cast<float>(smp.arc / s_.sidewalk_period);
      };
      // A step that the path itself does not climb: where two levels part.
      if (std::abs((a.road.y() - b.road.y()) - (a.path_y - b.path_y)) > s_.road_step_max) continue;
      const bool stacked = Stacked(k) || Stacked(k + 1);
      AddGroundQuad(a, b, -R, R, 0.f, 1.f, rv(a), rv(b), road_tex, kRoadLayer, stacked);
      AddGroundQuad(a, b, R, R + S, 0.f, 1.f, wv(a), wv(b), walk_tex, kSidewalkLayer, stacked);
      AddGroundQuad(a, b, -R, -R - S, 0.f, 1.f, wv(a), wv(b), walk_tex, kSidewalkLayer, stacked);
    }
    w_.road_length_ += samples_[k1].arc - samples_[k0].arc;
    for (double side : {1.0, -1.0}) {
      placeBuildings(k0, k1, side, rng);
      placePoles(k0, k1, side, rng);
      placeSlots(k0, k1, side);
    }
  }

  void placeBuildings(std::size_t k0, std::size_t k1, double side, Rng& rng) {
    const double start = samples_[k0].arc, end = samples_[k1].arc;
    double a = start + rng.uniform(0, kLotStepOnFailure);
    while (a < end - kMinBuildingWidth) {
      if (rng.chance(s_.gap_probability)) {
        a += rng.uniform(s_.gap_min, s_.gap_max);
        continue;
      }
      const double width = rng.uniform(s_.building_width_min, s_.building_width_max);
      const double setback = rng.uniform(s_.setback_min, s_.setback_max);
      const double depth = rng.uniform(s_.building_depth_min, s_.building_depth_max);
      const double height = rng.uniform(s_.building_height_min, s_.building_height_max);
      const double spacing = rng.uniform(0, s_.building_spacing_max);
      bool placed = false;
      for (double shrink : {1.0, 0.65, 0.45}) {
        const double w = std::min(width * shrink, end - a);
        if (w < kMinBuildingWidth) break;
        const Sample sa = Interpolate(k0, k1, a), sb = Interpolate(k0, k1, a + w);
        Footprint f;
        f.a = sa.road + sa.right * (side * setback);
        f.b = sb.road + sb.right * (side * setback);
        const Eigen::Vector3d along = Horizontal(f.b - f.a);
        f.outward = RightOf(along) * side;
        f.depth = depth;
        if (!FootprintFits(f)) continue;
        Building b;
        b.footprint = f;
        b.height = height + std::abs(sa.road.y() - sb.road.y()) + s_.plinth_sink;
        const double base = std::max(sa.road.y(), sb.road.y());
        const double lowest = LowestStackedRoad(f, base);
        b.height += lowest - base;
        footprints_.insert(f.centre(), static_cast<int>(w_.buildings_.size()));
        w_.buildings_.push_back(b);
        building_base_.push_back(lowest + s_.plinth_sink);
        a += w + spacing;
        placed = true;
        break;
      }
      if (!placed) a += kLotStepOnFailure;
    }
  }

  void placePoles(std::size_t k0, std::size_t k1, double side, Rng& rng) {
    const double start = samples_[k0].arc, end = samples_[k1].arc;
    const BoxUv pole_uv;
    for (double a = start + rng.uniform(0, s_.pole_spacing); a < end; a += s_.pole_spacing) {
      const Sample smp = Interpolate(k0, k1, a);
      const double lateral = side * (s_.road_half_width + s_.pole_inset);
      if (Clamp(smp, lateral) != lateral) continue;
      const Eigen::Vector3d base = smp.road + smp.right * lateral + kDown * s_.plinth_sink;
      if (!ClearOf(base, s_.object_clearance) || OnOtherRoad(base, a)) continue;
      AddBox(base, smp.tangent, s_.pole_width, s_.pole_width, s_.pole_height + s_.plinth_sink,
             pole_uv, pole_tex_, s_.lighting, &w_.triangles_);
      if (!rng.chance(s_.sign_probability)) continue;
      // The plate faces traffic coming along the tangent; its back is bare metal.
      const Eigen::Vector3d centre =
          smp.road + smp.right * lateral - smp.tangent * (s_.pole_width / 2 + kSignPlateOffset);
      const Eigen::Vector3d half = smp.right * (s_.sign_size / 2);
      const double y_mid = smp.road.y() - s_.sign_height;
      const int sign = sign_tex_ + rng.integer(0, s_.sign_variants - 1);
      AddWall(centre - half, centre + half, y_mid + s_.sign_size / 2, y_mid - s_.sign_size / 2,
              -smp.tangent, UvRect{}, sign, s_.lighting, &w_.triangles_);
      AddWall(centre - half, centre + half, y_mid + s_.sign_size / 2, y_mid - s_.sign_size / 2,
              smp.tangent, UvRect{}, pole_tex_, s_.lighting, &w_.triangles_);
    }
  }

  void placeSlots(std::size_t k0, std::size_t k1, double side) {
    const double start = samples_[k0].arc, end = samples_[k1].arc;
    const double lateral = side * (s_.road_half_width - s_.parking_lane_width / 2);
    for (double a = start + s_.parking_slot_length / 2; a < end; a += s_.parking_slot_length) {
      const Sample smp = Interpolate(k0, k1, a);
      if (Clamp(smp, lateral) != lateral) continue;
      const Eigen::Vector3d p = smp.road + smp.right * lateral;
      if (!ClearOf(p, s_.object_clearance) || OnOtherRoad(p, a)) continue;
      // Cars park facing the direction of their lane.
      w_.slot_grid_.insert(p, static_cast<int>(w_.slots_.size()));
      w_.slots_.push_back({p, side > 0 ? smp.tangent : Eigen::Vector3d(-smp.tangent)});
    }
  }

  void buildFacades() {
    const int first = w_.textures_.reserve(static_cast<int>(w_.buildings_.size()));
    const double side_period = kSideWallPeriodTexels / ts_.facade_texels_per_metre;
    for (std::size_t i = 0; i < w_.buildings_.size(); ++i) {
      Building& b = w_.buildings_[i];
      const Footprint& f = b.footprint;
      b.facade_texture = first + static_cast<int>(i);
      const double y_base = building_base_[i];
      const double y_top = y_base - b.height;
      FacadeSpec spec{GroundDistance(f.a, f.b), b.height};
      jobs_.push_back({b.facade_texture, [this, spec, i] {
                         return MakeFacadeTexture(spec, ts_, DeriveSeed(seed_, kFacadeStream, i));
                       }});
      const Eigen::Vector3d along = Horizontal(f.b - f.a);
      const Eigen::Vector3d a2 = f.a + f.outward * f.depth, b2 = f.b + f.outward * f.depth;
      const int side_tex = side_tex_ + static_cast<int>(Mix64(seed_ + i) % s_.side_wall_variants);
      const auto tiled = [&](double length) {
        return UvRect{0.f, 0.f, static_cast<float>(length / side_period),
                      static_cast<float>(b.height / side_period)};
      };
      AddWall(f.a, f.b, y_base, y_top, -f.outward, UvRect{}, b.facade_texture, s_.lighting,
              &w_.triangles_);
      AddWall(a2, b2, y_base, y_top, f.outward, tiled(spec.width_m), side_tex, s_.lighting,
              &w_.triangles_);
      AddWall(f.a, a2, y_base, y_top, -along, tiled(f.depth), side_tex, s_.lighting,
              &w_.triangles_);
      AddWall(f.b, b2, y_base, y_top, along, tiled(f.depth), side_tex, s_.lighting, &w_.triangles_);
    }
  }

  void generateTextures(int threads) {
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
      for (std::size_t j = next++; j < jobs_.size(); j = next++)
        w_.textures_.set(jobs_[j].id, jobs_[j].make());
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }

  struct TextureJob {
    int id;
    std::function<cv::Mat()> make;
  };

  World& w_;
  const WorldSettings& s_;
  const TextureSettings& ts_;
  std::uint64_t seed_;
  std::vector<Sample> samples_;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> keep_segments_;
  double keep_reach_ = 0;  ///< half the longest keep-clear segment, metres
  SpatialGrid keep_;
  SpatialGrid roads_;
  SpatialGrid footprints_;
  std::vector<double> building_base_;
  std::vector<bool> stacked_;  ///< per sample; empty when the world has a single level
  std::vector<std::size_t> shared_candidates_;  ///< findChunks' scratch, kept to reuse memory
  std::vector<TextureJob> jobs_;
  int road_tex_ = 0, sidewalk_tex_ = 0, side_tex_ = 0, sign_tex_ = 0, pole_tex_ = 0;
};

World World::Build(const std::vector<Eigen::Vector3d>& path,
                   const std::vector<std::vector<Eigen::Vector3d>>& keep_clear,
                   const WorldSettings& settings, const TextureSettings& texture_settings,
                   std::uint64_t seed, int threads) {
  World world(settings);
  WorldBuilder(&world, texture_settings, seed).run(path, keep_clear, threads);
  return world;
}

void World::indexTriangles() {
  max_triangle_radius_ = 0;
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    const Triangle& t = triangles_[i];
    const Eigen::Vector3f c = (t.p[0] + t.p[1] + t.p[2]) / 3.f;
    for (const auto& p : t.p)
      max_triangle_radius_ = std::max(max_triangle_radius_, static_cast<double>((p - c).norm()));
    grid_.insert(c.cast<double>(), static_cast<int>(i));
  }
}

}  // namespace hgi::sim
