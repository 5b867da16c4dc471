#pragma once
// What the HGI thread has found so far, one entry per processed HGI frame in time order:
// written by the HGI thread, read by loop closing's HGI source without waiting for more.

#include <cstddef>
#include <mutex>
#include <vector>

namespace hgi::slam {

struct HgiFrameResult {
  std::size_t frame = 0;  ///< the HGI frame (centre of its triple), input index
  double timestamp = 0;
  bool stored = false;    ///< added to the HGI databases
  bool accepted = false;  ///< the detector accepted a loop for it
  std::size_t match_frame = 0;  ///< the accepted match (an earlier HGI frame)
  double match_timestamp = 0;
  double score = 0;  ///< the detector's score of the match
};

class HgiResults {
 public:
  /// Appends a result; timestamps must not decrease.
  void add(const HgiFrameResult& result);
  /// Accepted results with after < timestamp <= until.
  std::vector<HgiFrameResult> acceptedBetween(double after, double until) const;
  /// Whether a frame with from <= timestamp <= to was stored.
  bool storedWithin(double from, double to) const;
  std::size_t size() const;
  /// Every result so far, in time order (the run's hgi_frames.csv).
  std::vector<HgiFrameResult> all() const;

 private:
  mutable std::mutex mutex_;
  std::vector<HgiFrameResult> results_;
};

}  // namespace hgi::slam
