#pragma once
// ORB-SLAM2's loop detector on the bag-of-words place database (LoopClosing::DetectLoop and
// KeyFrameDatabase::DetectLoopCandidates): candidates score at least as high as the keyframe's
// least similar covisible neighbour, share at least 0.8 of the most shared words, and are
// grouped with their covisible neighbours by accumulated score; a candidate is handed on only
// when its group was consistent with candidate groups of the previous keyframes three times.

#include <mutex>
#include <set>
#include <vector>

#include "hgi/slam/closing/closing_settings.h"
#include "hgi/slam/closing/loop_candidate_source.h"

namespace hgi::slam {

class BowPlaceRecognizer;

class OrbLoopSource : public LoopCandidateSource {
 public:
  OrbLoopSource(const BowPlaceRecognizer& place, OrbLoopSourceSettings settings = {});
  std::string name() const override { return "orb (bag of words)"; }
  std::vector<LoopCandidate> candidates(const std::shared_ptr<KeyFrame>& keyframe) override;
  /// Drops the consistent groups: their keyframe ids belong to the old map.
  void reset() override { groups_.clear(); }

  /// Candidates before the consistency check (DetectLoopCandidates), for tests. `trace`, when
  /// given, receives every keyframe sharing words with the query and where it dropped out.
  std::vector<LoopCandidate> rawCandidates(const std::shared_ptr<KeyFrame>& keyframe,
                                           std::vector<LoopQueryRecord>* trace = nullptr) const;
  /// With OrbLoopSourceSettings::record_queries.
  std::vector<LoopQueryRecord> queryRecords() const override;

 private:
  struct ConsistentGroup {
    std::set<std::uint64_t> keyframes;
    int consistency = 0;
  };

  const BowPlaceRecognizer& place_;
  OrbLoopSourceSettings settings_;
  std::vector<ConsistentGroup> groups_;  ///< mvConsistentGroups
  mutable std::mutex records_mutex_;
  std::vector<LoopQueryRecord> records_;
};

}  // namespace hgi::slam
