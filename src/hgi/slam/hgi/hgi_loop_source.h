#pragma once
// Loop candidates from the HGI thread (DESIGN.md section 1): for a keyframe, the HGI
// detector's accepted matches of the HGI frames near that keyframe in time (those not handed
// on before, unless HGI.source.everyKeyFrame) are mapped to the keyframes nearest in time to the
// matched frames (in the map, not culled), each handed on with its best covisible neighbours. They
// replace the ORB candidates; verification and correction are loop closing's. When HGI stored
// nothing near the keyframe in time (the thread lags, skipped those triples, or the camera stood
// still), the ORB source answers instead. Never waits for the HGI thread: it uses what was
// delivered.

#include <cstdint>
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
  int hgi_matches = 0;       ///< accepted HGI matches handed on (per keyframe with everyKeyFrame)
  int unmapped_matches = 0;  ///< no keyframe near the matched frame in time
};

/// One accepted HGI match taken up by a keyframe query: where it went (the run's
/// hgi_matches.csv, to tell a missed loop's cause: no match, no keyframe near, or handed on
/// and rejected by verification).
struct HgiHandOn {
  std::uint64_t query_keyframe = 0, query_frame = 0;
  double query_timestamp = 0;
  std::size_t hgi_frame = 0, match_frame = 0;  ///< the HGI frame and its accepted match
  double match_timestamp = 0, score = 0;
  bool mapped = false;  ///< a keyframe lay near the matched frame in time
  std::uint64_t mapped_keyframe = 0, mapped_frame = 0;
  int candidates = 0;  ///< keyframes this match added to the query's candidates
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
  /// Every match handed on (or left without a keyframe), in query order. Read after the run.
  const std::vector<HgiHandOn>& handOns() const { return hand_ons_; }

 private:
  std::shared_ptr<const HgiResults> results_;
  const Map& map_;
  std::unique_ptr<LoopCandidateSource> fallback_;
  HgiSourceSettings settings_;
  std::unordered_set<std::size_t> handed_on_;  ///< HGI frames whose match was handed on (once only)
  double latest_timestamp_ = -std::numeric_limits<double>::infinity();  ///< newest keyframe seen
  double horizon_ = -std::numeric_limits<double>::infinity();  ///< matched frames up to it: old map
  HgiSourceCounts counts_;
  std::vector<HgiHandOn> hand_ons_;
};

}  // namespace hgi::slam
