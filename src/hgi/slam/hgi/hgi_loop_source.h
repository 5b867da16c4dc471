#pragma once
// Loop candidates from the HGI thread (DESIGN.md section 1): for a keyframe, the HGI
// detector's accepted matches of the HGI frames near that keyframe in time (those not handed
// on before) are mapped to the keyframes nearest in time to the matched frames (in the map,
// not culled), each handed on with its best covisible neighbours. They replace the ORB
// candidates; verification and correction are loop closing's. When HGI stored nothing near
// the keyframe in time (the thread lags, skipped those triples, or the camera stood still),
// the ORB source answers instead. Never waits for the HGI thread: it uses what was delivered.

#include <limits>
#include <memory>
#include <string>
#include <unordered_set>
#include <vector>

#include "hgi/slam/closing/loop_candidate_source.h"
#include "hgi/slam/hgi/hgi_results.h"
#include "hgi/slam/hgi/hgi_settings.h"

namespace hgi::slam {

class Map;

/// Source names written with each accepted loop.
inline constexpr const char* kHgiSourceName = "hgi";
inline constexpr const char* kOrbFallbackName = "orb fallback";

/// Which source answered, over a run.
struct HgiSourceCounts {
  int hgi_queries = 0;       ///< HGI covered the keyframe
  int fallback_queries = 0;  ///< the ORB source answered
  int hgi_matches = 0;       ///< accepted HGI matches handed on
  int unmapped_matches = 0;  ///< no keyframe near the matched frame in time
};

class HgiLoopSource : public LoopCandidateSource {
 public:
  /// `fallback` is queried for every keyframe (its temporal consistency needs every query)
  /// and used when HGI has nothing near.
  HgiLoopSource(std::shared_ptr<const HgiResults> results, const Map& map,
                std::unique_ptr<LoopCandidateSource> fallback, HgiSourceSettings settings = {});
  std::string name() const override;
  std::vector<LoopCandidate> candidates(const std::shared_ptr<KeyFrame>& keyframe) override;
  void skipped(const std::shared_ptr<KeyFrame>& keyframe) override;
  /// Resets the fallback; HGI matches of frames up to the last keyframe seen are dropped from
  /// now on: those frames belong to the old map (the HGI databases are per frame and stay).
  void reset() override;

  /// The keyframe nearest in time to `timestamp` among the map's good keyframes older than
  /// `query`; null when none lies within the settings' gap.
  std::shared_ptr<KeyFrame> nearestKeyFrame(double timestamp, const KeyFrame& query) const;
  HgiSourceCounts counts() const { return counts_; }

 private:
  std::shared_ptr<const HgiResults> results_;
  const Map& map_;
  std::unique_ptr<LoopCandidateSource> fallback_;
  HgiSourceSettings settings_;
  std::unordered_set<std::size_t> handed_on_;  ///< HGI frames whose match was handed on
  double latest_timestamp_ = -std::numeric_limits<double>::infinity();  ///< newest keyframe seen
  double horizon_ = -std::numeric_limits<double>::infinity();  ///< matched frames up to it: old map
  HgiSourceCounts counts_;
};

}  // namespace hgi::slam
