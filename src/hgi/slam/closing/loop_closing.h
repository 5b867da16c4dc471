#pragma once
// Loop closing (ORB-SLAM2's LoopClosing), fed with the keyframes local mapping has finished:
// candidates from a LoopCandidateSource, verification by a Sim(3) between the keyframes
// (BoW-guided ORB matches, RANSAC with Horn's closed form, guided matching, Ceres
// optimisation, projection of the loop's map points), then the correction (local mapping
// paused, the Sim(3) propagated through the covisible keyframes and their points, duplicates
// fused, the essential graph optimised) and a global bundle adjustment in its own thread that
// a newer loop interrupts. Runs in its own thread, or in the caller's (sequential mode, where
// the global bundle adjustment runs inline too).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hgi/geometry/se3.h"
#include "hgi/slam/closing/closing_settings.h"
#include "hgi/slam/closing/loop_candidate_source.h"
#include "hgi/slam/closing/loop_matching.h"
#include "hgi/slam/closing/sim3_optimizer.h"
#include "hgi/slam/match/matcher_settings.h"
#include "hgi/slam/optimize/optimizer_settings.h"
#include "hgi/util/bounded_queue.h"
#include "hgi/util/timing_stats.h"

namespace hgi::slam {

class KeyFrame;
class LocalMapping;
class Map;
class MapPoint;
class PlaceRecognizer;

/// One accepted loop.
struct LoopRecord {
  std::uint64_t query_keyframe = 0, matched_keyframe = 0;
  std::uint64_t query_frame = 0, matched_frame = 0;
  double query_timestamp = 0;
  int bow_matches = 0;        ///< keyframe-to-keyframe matches of the candidate
  int sim3_inliers = 0;       ///< after the Sim(3) optimisation
  int projected_matches = 0;  ///< with the loop's map points projected (the acceptance count)
  double scale = 1;           ///< scale of the correction at the query keyframe
  double correction_m = 0;    ///< how far the correction moves the query keyframe (map units)
  double travel = 0;          ///< keyframe path from the matched keyframe to the query
  std::string source;         ///< the candidate's source (orb, hgi, orb fallback)
  double correction_ms = 0, essential_graph_ms = 0;
  std::size_t essential_nodes = 0, essential_edges = 0;
  /// The query and its covisible keyframes, corrected with the loop's Sim(3) before the
  /// essential graph, and the oldest frame among them.
  std::size_t corrected_keyframes = 0;
  std::uint64_t oldest_corrected_frame = 0;
  /// The query frame whose verification found the loop; query_frame is the keyframe that
  /// confirmed it last and was corrected (the same without temporal confirmation).
  std::uint64_t detected_frame = 0;
  int confirmations = 0;  ///< next keyframes that found the loop again
};

/// One try of a next keyframe to find a verified loop again (the run's loop_confirmations.csv).
struct LoopConfirmationRecord {
  std::uint64_t keyframe = 0, frame = 0;  ///< the keyframe trying
  std::uint64_t detected_frame = 0;       ///< the query that verified the loop
  std::uint64_t matched_keyframe = 0, matched_frame = 0;
  int projected = 0, optimised = -1, reprojected = -1;
  int keyframe_points = 0;  ///< the trying keyframe's map points (LoopClosing.lowTexture.*)
  int fused = -1;           ///< matches to fuse at the correcting keyframe (-1: not reached)
  double rotation_deg = 0, correction_m = 0, travel = 0;
  /// confirmed (the count grows), corrected (the last confirmation: the loop is closed here),
  /// missed, implausible (found, but the correction fails the plausibility bounds),
  /// few_projected (found, but fewer than min_projected_matches to fuse at the correcting
  /// keyframe) or dropped (missed max_misses times in a row, or a keyframe of the loop culled:
  /// the loop is forgotten).
  std::string outcome;
};

/// One candidate that reached verification and what became of it (the run's
/// loop_candidates.csv: the statistics to choose verification thresholds offline).
struct LoopCandidateRecord {
  std::uint64_t query_keyframe = 0, matched_keyframe = 0;
  std::uint64_t query_frame = 0, matched_frame = 0;
  double score = 0;
  std::string source;
  int bow_matches = 0;  ///< with the candidate alone
  /// Good map points the query and the candidate keyframe hold when the query is verified
  /// (the early map's keyframes hold few: docs/SLAM.md, "The KITTI 07 revisit").
  int query_points = 0, matched_points = 0;
  /// With the candidate's covisible keyframes (LoopClosing.bowCandidateCovisibles; -1: off).
  int bow_matches_covisibles = -1;
  std::uint64_t reference_frame = 0;  ///< the keyframe the Sim(3) was solved against
  int guided_matches = -1;       ///< most matches after the region's guided projection (-1: none)
  int failed_optimisations = 0;  ///< RANSAC hypotheses with too few inliers after OptimizeSim3
  // From here on only for the candidate whose similarity was verified (-1 / 0 otherwise).
  int sim3_inliers = -1;
  int projected_matches = -1;
  double correction_m = 0, travel = 0, scale = 0;
  double rotation_deg = 0;             ///< rotation the correction applies to the query
  std::vector<int> covisible_matches;  ///< per covisible keyframe of the query
  int covisible_verified = 0;
  /// few_bow_matches, near_query (the candidate's region holds a neighbour of the query),
  /// ransac_failed, few_guided (no hypothesis reached the guided matches), not_tried (another
  /// candidate verified first), few_projected, implausible (moved too far), implausible_rotation,
  /// not_in_covisibles or accepted.
  std::string outcome;
};

/// Why candidates were rejected (counts over the run).
struct LoopVerificationCounts {
  int queries = 0, with_candidates = 0, candidates = 0;
  int few_bow_matches = 0, ransac_failed = 0, few_inliers = 0, few_projected = 0, accepted = 0;
  int implausible = 0;           ///< correction too large for the path travelled
  int implausible_rotation = 0;  ///< correction turns the query more than drift can
  int not_in_covisibles = 0;     ///< too few of the query's covisible keyframes see the loop
  int near_query = 0;  ///< the candidate's covisible region holds a neighbour of the query
  int few_guided = 0;  ///< RANSAC hypotheses with too few matches after the guided projection
  /// Temporal confirmation: verified loops put to confirmation, those forgotten unconfirmed
  /// and those a newer verified loop replaced while they waited.
  int pending = 0, unconfirmed = 0, replaced = 0;
};

/// What verifying one keyframe's candidates found.
struct LoopVerification {
  bool accepted = false;
  std::shared_ptr<KeyFrame> matched;
  geometry::Sim3 S_cw;           ///< corrected pose of the query keyframe
  PointMatches current_matches;  ///< per keypoint of the query: the loop point
  std::vector<std::shared_ptr<MapPoint>> loop_points;  ///< points of the matched neighbourhood
  LoopRecord record;
};

class LoopClosing {
 public:
  LoopClosing(LoopClosingSettings settings, MatcherSettings matcher, BundleAdjustmentSettings ba,
              Map& map, PlaceRecognizer& place, LocalMapping& mapping,
              std::unique_ptr<LoopCandidateSource> source);
  ~LoopClosing();
  LoopClosing(const LoopClosing&) = delete;
  LoopClosing& operator=(const LoopClosing&) = delete;

  void startThread();
  /// Processes what is queued, finishes a running global BA, ends the thread.
  void stopThread();
  /// Queues a keyframe local mapping has finished (never blocks; dropped when full).
  void insertKeyFrame(const std::shared_ptr<KeyFrame>& keyframe);
  /// Sequential mode: detection, correction and global BA for every queued keyframe here.
  void processQueued();
  /// Map reset (tracking lost before the map grew), before the map is cleared: requestReset()
  /// then finishReset(). Afterwards no keyframe of the old map reaches detection.
  void reset();
  /// Drops the queued keyframes and every keyframe queued before this call that the thread
  /// takes up later; returns at once.
  void requestReset();
  /// Waits for the keyframe in progress, then stops a running global BA and forgets the
  /// source's state and the last loop (keyframe ids start again at 0 in the new map).
  void finishReset();
  /// Keyframes waiting for detection.
  std::size_t queued() const { return queue_.size(); }

  /// Verification alone (no correction), for tests and for other callers.
  LoopVerification verify(const std::shared_ptr<KeyFrame>& keyframe,
                          const std::vector<LoopCandidate>& candidates);

  std::string sourceName() const { return source_->name(); }
  std::vector<LoopRecord> loops() const;
  std::vector<LoopCandidateRecord> candidateRecords() const;
  std::vector<LoopConfirmationRecord> confirmationRecords() const;
  /// Loops wait for the next keyframes' confirmation (LoopClosing.confirmKeyFrames > 0).
  bool confirmsLoops() const { return settings_.confirmation.keyframes > 0; }
  /// The candidate source's per-query records (LoopClosing.recordQueries; empty otherwise).
  std::vector<LoopQueryRecord> queryRecords() const { return source_->queryRecords(); }
  LoopVerificationCounts counts() const;
  int globalBAsFinished() const { return gba_finished_; }
  int globalBAsInterrupted() const { return gba_interrupted_; }
  const TimingStats& detectionTiming() const { return detection_timing_; }
  const TimingStats& verificationTiming() const { return verification_timing_; }
  const TimingStats& correctionTiming() const { return correction_timing_; }
  const TimingStats& essentialGraphTiming() const { return essential_timing_; }
  const TimingStats& globalBATiming() const { return gba_timing_; }

 private:
  /// A queued keyframe and the reset generation it was queued in.
  struct Queued {
    std::shared_ptr<KeyFrame> keyframe;
    std::uint64_t generation = 0;
  };

  /// A verified loop waiting for the next keyframes to find it again.
  struct PendingLoop {
    std::shared_ptr<KeyFrame> last;  ///< the keyframe that verified or last confirmed it
    geometry::Sim3 S_lw;             ///< its corrected pose
    LoopVerification loop;           ///< as verified (matched keyframe, loop points, record)
    int confirmations = 0, misses = 0;
  };

  void run();
  /// Processes `item` unless a reset came after it was queued.
  void take(const Queued& item);
  void process(const std::shared_ptr<KeyFrame>& keyframe);
  void correct(const std::shared_ptr<KeyFrame>& keyframe, LoopVerification& loop);
  /// Waits for confirmation, or corrects at once when none is asked for.
  void accept(const std::shared_ptr<KeyFrame>& keyframe, LoopVerification& loop);
  /// Tries the pending loop from `keyframe`; true when the keyframe confirmed it. With enough
  /// confirmations `confirmed` receives the loop to correct at `keyframe`.
  bool confirm(const std::shared_ptr<KeyFrame>& keyframe,
               std::optional<LoopVerification>* confirmed);
  void dropPending();
  bool heldByPending(const std::shared_ptr<KeyFrame>& keyframe) const;
  /// OptimizeSim3's settings, shared by verification and confirmation (LoopClosing.sim3*).
  Sim3OptimizationSettings sim3Optimization() const;
  /// Lets the keyframe be culled again, unless the pending loop holds it.
  void release(const std::shared_ptr<KeyFrame>& keyframe);
  /// The shortest keyframe path from `first` to `last`, through the loop edges of the loops
  /// closed so far (ShortestKeyFramePath): the path the drift has grown over.
  double keyFramePath(std::uint64_t first, std::uint64_t last) const;
  void startGlobalBA(std::uint64_t loop_id);
  void runGlobalBA(std::uint64_t loop_id);
  void solveAndApplyGlobalBA(std::uint64_t loop_id);
  void stopGlobalBA();

  LoopClosingSettings settings_;
  MatcherSettings matcher_;
  BundleAdjustmentSettings ba_;
  Map& map_;
  PlaceRecognizer& place_;
  LocalMapping& mapping_;
  std::unique_ptr<LoopCandidateSource> source_;

  BoundedQueue<Queued> queue_;
  std::thread thread_;
  std::atomic<std::uint64_t> generation_{0};  ///< resets requested so far
  /// Held while one keyframe is processed (and by finishReset), so a reset never overlaps one.
  std::mutex work_mutex_;
  std::optional<PendingLoop> pending_;
  std::uint64_t last_loop_keyframe_ = 0;
  bool any_loop_ = false;

  std::thread gba_thread_;
  std::atomic<bool> gba_abort_{false};
  std::atomic<int> gba_finished_{0}, gba_interrupted_{0};

  mutable std::mutex records_mutex_;
  std::vector<LoopRecord> loops_;
  std::vector<LoopCandidateRecord> candidate_records_;
  std::vector<LoopConfirmationRecord> confirmation_records_;
  LoopVerificationCounts counts_;
  TimingStats detection_timing_, verification_timing_, correction_timing_, essential_timing_,
      gba_timing_;
};

}  // namespace hgi::slam
