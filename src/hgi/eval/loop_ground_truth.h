#pragma once
// Loop-closure ground truth from poses (DESIGN.md section 5). Frame j is a true revisit of
// query i when
//   i - j > min_gap frames,
//   the path travelled from j to i is at least min_travel metres, and
//   |p_i - p_j| <= radius (3-D camera positions).
// The travel condition keeps a stopped vehicle's own past from counting as a loop; min_travel 0
// gives the literature's frame-gap-only variant. With the defaults the query counts of KITTI
// 00, 05 and 06 are 819, 459 and 271, as in the published ground-truth matrices (the counts do
// not change if any of the three inequalities is made strict or non-strict, or with 2-D x-z
// positions).
// Built from poses (not bare positions), it also knows each camera's viewing direction (its
// optical axis in the world), and so which loop queries have a revisit seen the same way: a
// forward camera driving the other way sees the other side of the scene (KITTI 08, part of
// 02), which no appearance-based detector can match; the split says how much recall is
// reachable at all (docs/LOOPS.md).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hgi/io/trajectory.h"

namespace hgi::eval {

struct LoopRule {
  double radius = 6.0;       ///< metres; the common KITTI choice
  int min_gap = 50;          ///< frames; the pair is a loop only if i - j > min_gap
  double min_travel = 30.0;  ///< metres of path between j and i; 0 = frame-gap-only variant
  /// A revisit is seen the same way when the two viewing directions are at most this many
  /// degrees apart: 90 puts both cameras' views into the same half-space. A reporting split
  /// only; it never changes which pairs are loops.
  double same_direction_deg = 90.0;

  /// The same rule without the travel condition.
  LoopRule FrameGapOnly() const;
  std::string Describe() const;
};

class LoopGroundTruth {
 public:
  LoopGroundTruth(std::vector<Eigen::Vector3d> positions, const LoopRule& rule);
  /// With viewing directions (the poses' optical axes), so the same-direction split exists.
  LoopGroundTruth(const io::Trajectory& poses, const LoopRule& rule);

  /// Whether (query, match) meets the rule; false for indices outside the trajectory.
  bool IsLoopPair(long query, long match) const;
  /// Whether some earlier frame is a true revisit of `query`.
  bool HasLoop(std::size_t query) const { return has_loop_.at(query); }
  const std::vector<bool>& has_loop() const { return has_loop_; }
  /// Number of query frames with a loop.
  std::size_t CountLoopQueries() const;
  /// Whether viewing directions are known (built from poses).
  bool HasDirections() const { return !directions_.empty(); }
  /// The smallest angle, in degrees, between the query's viewing direction and a true
  /// revisit's; empty without directions or without a loop.
  std::optional<double> RevisitAngleDeg(std::size_t query) const;
  /// Whether the query has a true revisit seen the same way (rule().same_direction_deg);
  /// false without directions.
  bool HasSameDirectionLoop(std::size_t query) const;

  std::size_t size() const { return positions_.size(); }
  const LoopRule& rule() const { return rule_; }
  /// Path length from frame 0 to frame i.
  double PathLength(std::size_t i) const { return path_.at(i); }

 private:
  /// `directions` empty (unknown) or one unit optical axis per position.
  LoopGroundTruth(std::vector<Eigen::Vector3d> positions, std::vector<Eigen::Vector3d> directions,
                  const LoopRule& rule);
  void MarkQueriesWithLoop();

  std::vector<Eigen::Vector3d> positions_;
  std::vector<Eigen::Vector3d> directions_;  // unit optical axes in the world; empty: unknown
  std::vector<double> path_;  // prefix sums of the step lengths
  LoopRule rule_;
  std::vector<bool> has_loop_;
  std::vector<double> revisit_angle_deg_;  // per frame with a loop (directions known), else NaN
};

}  // namespace hgi::eval
