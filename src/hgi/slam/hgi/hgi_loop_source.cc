#include "hgi/slam/hgi/hgi_loop_source.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"

namespace hgi::slam {

HgiLoopSource::HgiLoopSource(std::shared_ptr<const HgiResults> results, const Map& map,
                             std::unique_ptr<LoopCandidateSource> fallback,
                             HgiSourceSettings settings)
    : results_(std::move(results)), map_(map), fallback_(std::move(fallback)), settings_(settings) {}

std::string HgiLoopSource::name() const {
  return std::string(kHgiSourceName) + " (ORB fallback: " + fallback_->name() + ")";
}

std::shared_ptr<KeyFrame> HgiLoopSource::nearestKeyFrame(double timestamp, const KeyFrame& query) const {
  std::shared_ptr<KeyFrame> best;
  double best_gap = std::numeric_limits<double>::infinity();
  for (const auto& kf : map_.keyFrames()) {
    if (kf->isBad() || kf->id >= query.id) continue;
    const double gap = std::abs(kf->timestamp - timestamp);
    if (gap < best_gap) {
      best_gap = gap;
      best = kf;
    }
  }
  return best_gap <= settings_.max_keyframe_gap_s ? best : nullptr;
}

std::vector<LoopCandidate> HgiLoopSource::candidates(const std::shared_ptr<KeyFrame>& keyframe) {
  auto fallback = fallback_->candidates(keyframe);
  const double t = keyframe->timestamp;
  latest_timestamp_ = std::max(latest_timestamp_, t);
  // Matches of the HGI frames near the keyframe in time, each handed on once (or to every
  // keyframe near it, HGI.source.everyKeyFrame): a match the thread delivers after this query
  // (it lags) goes to a later keyframe still near it.
  const auto matches =
      results_->acceptedBetween(t - settings_.match_window_s, t + settings_.match_window_s);
  if (!results_->storedWithin(t - settings_.near_window_s, t + settings_.near_window_s)) {
    ++counts_.fallback_queries;
    for (auto& c : fallback) c.source = kOrbFallbackName;
    return fallback;
  }
  ++counts_.hgi_queries;

  std::unordered_set<std::uint64_t> taken{keyframe->id};  // the query, its neighbours, handed on
  for (const auto& kf : keyframe->covisibles()) taken.insert(kf->id);
  std::vector<LoopCandidate> out;
  const auto hand_on = [&](const std::shared_ptr<KeyFrame>& kf, double score) {
    if (kf->isBad() || !taken.insert(kf->id).second) return;
    out.push_back({kf, score, kHgiSourceName});
    ++hand_ons_.back().candidates;
  };
  for (const HgiFrameResult& m : matches) {
    if (m.match_timestamp <= horizon_) continue;
    if (!settings_.every_keyframe && !handed_on_.insert(m.frame).second) continue;
    const auto matched = nearestKeyFrame(m.match_timestamp, *keyframe);
    hand_ons_.push_back({keyframe->id, keyframe->frame_id, t, m.frame, m.match_frame,
                         m.match_timestamp, m.score, matched != nullptr,
                         matched ? matched->id : 0, matched ? matched->frame_id : 0, 0});
    if (!matched) {
      ++counts_.unmapped_matches;
      continue;
    }
    ++counts_.hgi_matches;
    hand_on(matched, m.score);
    for (const auto& kf : matched->bestCovisibles(settings_.covisible_neighbours))
      if (kf->id < keyframe->id) hand_on(kf, m.score);
  }
  return out;
}

void HgiLoopSource::skipped(const std::shared_ptr<KeyFrame>& keyframe) {
  latest_timestamp_ = std::max(latest_timestamp_, keyframe->timestamp);
  fallback_->skipped(keyframe);
}

void HgiLoopSource::reset() {
  fallback_->reset();
  horizon_ = latest_timestamp_;
}

}  // namespace hgi::slam
