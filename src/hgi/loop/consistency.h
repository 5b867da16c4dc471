#pragma once
// Temporal consistency of loop candidates, in the spirit of ORB-SLAM2's loop detection (a
// candidate must be consistent over 3 consecutive keyframes, LoopClosing::DetectLoop's
// mnCovisibilityConsistencyTh): a query's verified candidate counts only when the verified
// candidates of the queries just before it point at the same stretch of the past. A true
// revisit moves along the stored frames of the first pass, query after query; a look-alike
// street matched by its texture rarely gives consecutive queries neighbouring matches.
// Frame-level detectors have no covisibility graph, so "the same stretch" is a frame gap.

#include <cstddef>

namespace hgi::loop {

struct ConsistencySettings {
  /// Consecutive queries (this one included) whose verified candidates must chain (1: no
  /// test; ORB-SLAM2: 3; ours chosen on the training renders, docs/LOOPS.md, fifth round).
  std::size_t queries = 1;
  /// Largest distance, in input frames, between the matches of two consecutive queries for
  /// them to chain (ours: 10 HGI frames of 3, so a revisit driven up to about three times as
  /// fast or slow as the first pass still chains; docs/LOOPS.md, fifth round).
  long max_frame_gap = 30;
  /// Queries in a row without a verified candidate that a chain survives (they do not
  /// lengthen it): one view of a revisit that fails the verification (a car passing, the
  /// view turned away) no longer costs the next `queries` - 1 queries. 0: any such query
  /// breaks the chain, as ORB-SLAM2's consistency (ours; docs/LOOPS.md, seventh round).
  std::size_t max_misses = 0;
};

class ConsistencyFilter {
 public:
  explicit ConsistencyFilter(const ConsistencySettings& settings = {}) : settings_(settings) {}
  /// Called once per query, in order, with the frame its verified candidate matched (-1:
  /// none passed, or no candidate). True when this and the `queries` - 1 queries with a
  /// verified candidate before it all matched, each within `max_frame_gap` frames of the
  /// previous one, with at most `max_misses` queries in a row without one between them.
  bool update(long match);

 private:
  ConsistencySettings settings_;
  long last_match_ = -1;
  std::size_t chain_ = 0;   ///< chaining queries up to the last one
  std::size_t missed_ = 0;  ///< queries without a verified candidate since the chain's last
};

}  // namespace hgi::loop
