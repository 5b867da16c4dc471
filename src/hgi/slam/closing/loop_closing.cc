#include "hgi/slam/closing/loop_closing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <unordered_set>

#include <spdlog/spdlog.h>

#include "hgi/slam/closing/common_region.h"
#include "hgi/slam/closing/correction_plausibility.h"
#include "hgi/slam/closing/covisible_verification.h"
#include "hgi/slam/closing/essential_graph.h"
#include "hgi/slam/closing/keyframe_path.h"
#include "hgi/slam/closing/loop_confirmation.h"
#include "hgi/slam/closing/loop_global_ba.h"
#include "hgi/slam/closing/sim3_correspondences.h"
#include "hgi/slam/closing/sim3_optimizer.h"
#include "hgi/slam/closing/sim3_solver.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/mapping/local_mapping.h"
#include "hgi/slam/place/place_recognizer.h"
#include "hgi/util/memory.h"
#include "hgi/util/thread_cpu_timer.h"

namespace hgi::slam {

namespace {

// The map points of a keyframe and its best covisible keyframes, each once.
std::vector<std::shared_ptr<MapPoint>> RegionPoints(const std::shared_ptr<KeyFrame>& kf,
                                                    std::size_t covisibles) {
  auto region = kf->bestCovisibles(covisibles);
  region.push_back(kf);
  std::unordered_set<std::uint64_t> seen;
  std::vector<std::shared_ptr<MapPoint>> out;
  for (const auto& k : region)
    for (const auto& p : k->mapPoints())
      if (p && !p->isBad() && seen.insert(p->id).second) out.push_back(p);
  return out;
}

}  // namespace

LoopClosing::LoopClosing(LoopClosingSettings settings, MatcherSettings matcher,
                         BundleAdjustmentSettings ba, Map& map, PlaceRecognizer& place,
                         LocalMapping& mapping, std::unique_ptr<LoopCandidateSource> source)
    : settings_(settings),
      matcher_(matcher),
      ba_(ba),
      map_(map),
      place_(place),
      mapping_(mapping),
      source_(std::move(source)),
      queue_(settings.queue_capacity) {}

LoopClosing::~LoopClosing() {
  stopThread();
  stopGlobalBA();
}

void LoopClosing::startThread() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void LoopClosing::stopThread() {
  if (thread_.joinable()) {
    queue_.close();
    thread_.join();
  }
  // A global BA still running is let finish: its result is part of the run.
  if (gba_thread_.joinable()) gba_thread_.join();
}

void LoopClosing::insertKeyFrame(const std::shared_ptr<KeyFrame>& keyframe) {
  if (!queue_.tryPush({keyframe, generation_.load()}))
    spdlog::warn("loop closing queue full: keyframe {} skipped", keyframe->id);
}

void LoopClosing::run() {
  while (auto item = queue_.pop()) take(*item);
}

void LoopClosing::processQueued() {
  while (auto item = queue_.tryPop()) take(*item);
}

void LoopClosing::take(const Queued& item) {
  std::lock_guard work(work_mutex_);
  // Taken from the queue just before a reset dropped the rest: from the old map.
  if (item.generation != generation_.load()) return;
  process(item.keyframe);
}

void LoopClosing::reset() {
  requestReset();
  finishReset();
}

void LoopClosing::requestReset() {
  ++generation_;
  while (queue_.tryPop()) {
  }
}

void LoopClosing::finishReset() {
  std::lock_guard work(work_mutex_);
  // The global BA works on the map that is about to be cleared.
  stopGlobalBA();
  gba_abort_ = false;
  source_->reset();
  pending_.reset();  // its keyframes belong to the map being cleared
  any_loop_ = false;
  last_loop_keyframe_ = 0;
}

std::vector<LoopCandidateRecord> LoopClosing::candidateRecords() const {
  std::lock_guard lock(records_mutex_);
  return candidate_records_;
}

std::vector<LoopConfirmationRecord> LoopClosing::confirmationRecords() const {
  std::lock_guard lock(records_mutex_);
  return confirmation_records_;
}

std::vector<LoopRecord> LoopClosing::loops() const {
  std::lock_guard lock(records_mutex_);
  return loops_;
}

LoopVerificationCounts LoopClosing::counts() const {
  std::lock_guard lock(records_mutex_);
  return counts_;
}

void LoopClosing::process(const std::shared_ptr<KeyFrame>& keyframe) {
  if (keyframe->isBad()) return;
  ThreadCpuTimer detection_timer;
  // Too early in the map, or too soon after the last loop (ORB-SLAM2: 10 keyframes).
  const std::size_t gap = settings_.orb.min_keyframes;
  if (map_.numKeyFrames() <= gap || (any_loop_ && keyframe->id < last_loop_keyframe_ + gap)) {
    source_->skipped(keyframe);
    return;
  }
  keyframe->setNotErase();
  // A loop verified at an earlier keyframe is tried first; a keyframe that finds it again is
  // not queried for another (ORB-SLAM3's NewDetectCommonRegions).
  if (pending_) {
    std::optional<LoopVerification> confirmed;
    if (confirm(keyframe, &confirmed)) {
      source_->skipped(keyframe);
      detection_timing_.add(detection_timer.elapsedMs());
      if (confirmed) correct(keyframe, *confirmed);
      return;
    }
  }
  const auto candidates = source_->candidates(keyframe);
  detection_timing_.add(detection_timer.elapsedMs());
  {
    std::lock_guard lock(records_mutex_);
    ++counts_.queries;
    counts_.with_candidates += !candidates.empty();
    counts_.candidates += static_cast<int>(candidates.size());
  }
  if (candidates.empty()) {
    keyframe->setErase(map_);
    return;
  }
  ThreadCpuTimer verification_timer;
  LoopVerification loop = verify(keyframe, candidates);
  verification_timing_.add(verification_timer.elapsedMs());
  if (!loop.accepted) {
    keyframe->setErase(map_);
    return;
  }
  accept(keyframe, loop);
}

Sim3OptimizationSettings LoopClosing::sim3Optimization() const {
  Sim3OptimizationSettings o;
  o.chi2 = settings_.sim3_optimization_chi2;
  o.iterations = settings_.sim3_optimization_iterations;
  o.refine_iterations = settings_.sim3_refine_iterations;
  return o;
}

bool LoopClosing::heldByPending(const std::shared_ptr<KeyFrame>& keyframe) const {
  return pending_ && (keyframe == pending_->last || keyframe == pending_->loop.matched);
}

void LoopClosing::release(const std::shared_ptr<KeyFrame>& keyframe) {
  // The erase guard is one flag, not a count: a keyframe the pending loop needs stays kept.
  if (keyframe && !heldByPending(keyframe)) keyframe->setErase(map_);
}

void LoopClosing::accept(const std::shared_ptr<KeyFrame>& keyframe, LoopVerification& loop) {
  loop.record.detected_frame = keyframe->frame_id;
  if (settings_.confirmation.keyframes <= 0) {
    correct(keyframe, loop);
    return;
  }
  // A newer verified loop replaces one still waiting (ORB-SLAM3 does the same); the old one's
  // keyframes are released unless the new one holds them too.
  std::optional<PendingLoop> previous = std::move(pending_);
  PendingLoop p;
  p.last = keyframe;
  p.S_lw = loop.S_cw;
  p.loop = std::move(loop);
  pending_ = std::move(p);
  if (previous) {
    release(previous->last);
    release(previous->loop.matched);
  }
  std::lock_guard lock(records_mutex_);
  ++counts_.pending;
  counts_.replaced += previous.has_value();
}

void LoopClosing::dropPending() {
  if (!pending_) return;
  const PendingLoop p = std::move(*pending_);
  pending_.reset();
  release(p.last);
  release(p.loop.matched);
}

bool LoopClosing::confirm(const std::shared_ptr<KeyFrame>& keyframe,
                          std::optional<LoopVerification>* confirmed) {
  PendingLoop& p = *pending_;
  const std::shared_ptr<KeyFrame> matched = p.loop.matched;
  LoopConfirmationRecord r;
  r.keyframe = keyframe->id;
  r.frame = keyframe->frame_id;
  r.detected_frame = p.loop.record.detected_frame;
  r.matched_keyframe = matched->id;
  r.matched_frame = matched->frame_id;
  const bool usable = !matched->isBad() && !p.last->isBad();
  LoopConfirmation c;
  CorrectionPlausibility correction;
  if (usable) {
    c = ConfirmLoop(*keyframe, *p.last, p.S_lw, *matched, p.loop.loop_points,
                    settings_.confirmation, settings_.low_texture, sim3Optimization(), matcher_);
    r.travel = keyFramePath(matched->id, keyframe->id);
    correction = CheckCorrection(keyframe->pose(), ToSE3(c.S_cw), r.travel, settings_);
    r.rotation_deg = correction.rotation_deg;
    r.correction_m = correction.moved;
  }
  r.projected = c.projected;
  r.optimised = c.optimised;
  r.reprojected = c.reprojected;
  r.keyframe_points = c.keyframe_points;
  const double travel = r.travel;
  const bool last_needed = p.confirmations + 1 >= settings_.confirmation.keyframes;
  // The points fused into the correcting keyframe are found as verification finds them
  // (ORB-SLAM2's SearchByProjection within 10 px at TH_LOW), not with the confirmation's looser
  // Hamming bound: a wrong fusion joins two places for good. They must reach verification's
  // acceptance count too.
  PointMatches fused;
  int fused_count = 0;
  if (c.confirmed && correction.plausible() && last_needed) {
    fused.assign(keyframe->keypoints.size(), nullptr);
    fused_count = SearchByProjectionSim3(*keyframe, c.S_cw, p.loop.loop_points, &fused,
                                         settings_.projection_radius, matcher_);
  }
  r.fused = fused.empty() ? -1 : fused_count;
  const int min_fused = settings_.low_texture.Threshold(
      settings_.min_projected_matches, settings_.low_texture.projected_fraction, c.keyframe_points);
  const bool found =
      c.confirmed && correction.plausible() && (!last_needed || fused_count >= min_fused);
  const auto publish = [&](const char* outcome) {
    r.outcome = outcome;
    std::lock_guard lock(records_mutex_);
    confirmation_records_.push_back(std::move(r));
  };
  if (!found) {
    const bool drop = ++p.misses >= settings_.confirmation.max_misses || !usable;
    publish(drop                      ? "dropped"
            : !c.confirmed            ? "missed"
            : !correction.plausible() ? "implausible"
                                      : "few_projected");
    if (drop) {
      dropPending();
      std::lock_guard lock(records_mutex_);
      ++counts_.unconfirmed;
    }
    return false;
  }
  p.misses = 0;
  ++p.confirmations;
  const std::shared_ptr<KeyFrame> previous_last = p.last;
  p.last = keyframe;
  p.S_lw = c.S_cw;
  release(previous_last);
  if (!last_needed) {
    publish("confirmed");
    return true;
  }
  publish("corrected");
  LoopVerification loop = std::move(p.loop);
  pending_.reset();
  // Corrected with the verified similarity carried here, as ORB-SLAM3 does (its
  // DetectAndReffineSim3FromLastKF optimises one on this keyframe's matches, then reprojects and
  // corrects with the carried one); docs/SLAM.md, "Temporal confirmation".
  loop.S_cw = c.S_cw;
  loop.current_matches = std::move(fused);
  loop.record.projected_matches = fused_count;
  loop.record.travel = travel;
  loop.record.correction_m = correction.moved;
  loop.record.confirmations = settings_.confirmation.keyframes;
  *confirmed = std::move(loop);
  return true;
}

LoopVerification LoopClosing::verify(const std::shared_ptr<KeyFrame>& keyframe,
                                     const std::vector<LoopCandidate>& candidates) {
  LoopVerification out;
  struct Trial {
    std::shared_ptr<KeyFrame> kf;
    PointMatches matches;
    std::vector<std::size_t> slots;
    std::unique_ptr<Sim3Ransac> ransac;
    std::size_t record = 0;  ///< index into `records`
  };
  const bool region_mode = settings_.bow_candidate_covisibles > 0;
  std::vector<Trial> trials;
  std::vector<std::shared_ptr<KeyFrame>> references;  ///< Sim(3) references other than candidates
  std::vector<LoopCandidateRecord> records;
  LoopVerificationCounts counts;
  for (const auto& c : candidates) {
    if (!c.keyframe || c.keyframe->isBad()) continue;
    c.keyframe->setNotErase();
    Trial t;
    t.kf = c.keyframe;
    t.matches =
        SearchKeyFrames(*keyframe, *c.keyframe, place_.triangulationGroups(*keyframe, *c.keyframe),
                        settings_.bow_nn_ratio, true, matcher_);
    LoopCandidateRecord r;
    r.query_keyframe = keyframe->id;
    r.query_frame = keyframe->frame_id;
    r.matched_keyframe = c.keyframe->id;
    r.matched_frame = c.keyframe->frame_id;
    r.score = c.score;
    r.source = c.source;
    r.bow_matches = CountMatches(t.matches);
    r.query_points = keyframe->trackedMapPoints(1);
    r.matched_points = c.keyframe->trackedMapPoints(1);
    int gate = r.bow_matches;
    if (region_mode) {
      // ORB-SLAM3's DetectCommonRegionsFromBoW: the candidate's best covisible keyframes are
      // matched too, each point once, and the keyframe with the most matches is the reference
      // of the Sim(3).
      CommonRegion region = SearchCommonRegion(*keyframe, c.keyframe, std::move(t.matches),
                                               settings_.bow_candidate_covisibles,
                                               settings_.bow_nn_ratio, place_, matcher_);
      t.kf = region.reference;
      t.matches = std::move(region.matches);
      r.bow_matches_covisibles = gate = region.count;
      if (region.near_query) {
        ++counts.near_query;
        r.outcome = "near_query";
        records.push_back(std::move(r));
        continue;
      }
      if (t.kf != c.keyframe) {
        t.kf->setNotErase();
        references.push_back(t.kf);
      }
    }
    r.reference_frame = t.kf->frame_id;
    spdlog::debug(
        "loop candidate for keyframe {} (frame {}): keyframe {} (frame {}), score {:.4f}, "
        "{} BoW matches, {} with its covisible keyframes",
        keyframe->id, keyframe->frame_id, c.keyframe->id, c.keyframe->frame_id, c.score,
        r.bow_matches, r.bow_matches_covisibles);
    if (gate < settings_.min_bow_matches) {
      ++counts.few_bow_matches;
      r.outcome = "few_bow_matches";
      records.push_back(std::move(r));
      continue;
    }
    r.outcome = "not_tried";
    t.record = records.size();
    records.push_back(std::move(r));
    const auto corr = Sim3Correspondences(*keyframe, *t.kf, t.matches, settings_.ransac.chi2,
                                          &t.slots, region_mode);
    Sim3RansacSettings ransac = settings_.ransac;
    if (region_mode) ransac.min_inliers = settings_.region_ransac_min_inliers;
    t.ransac = std::make_unique<Sim3Ransac>(corr, ProjectionOf(*keyframe), ProjectionOf(*t.kf),
                                            ransac, static_cast<std::uint32_t>(keyframe->id));
    trials.push_back(std::move(t));
  }
  // Round-robin RANSAC over the candidates until one gives a verified similarity.
  std::vector<bool> open(trials.size(), true);
  std::size_t remaining = trials.size();
  const Sim3OptimizationSettings optimization = sim3Optimization();
  const auto close = [&](std::size_t k) {
    open[k] = false;
    --remaining;
    ++counts.ransac_failed;
    records[trials[k].record].outcome = "ransac_failed";
  };
  LoopCandidateRecord* verified_record = nullptr;
  while (remaining > 0 && !out.matched) {
    for (std::size_t k = 0; k < trials.size() && !out.matched; ++k) {
      if (!open[k]) continue;
      Trial& t = trials[k];
      const auto S12 = t.ransac->iterate(settings_.ransac.iterations_per_call);
      if (!S12) {
        if (t.ransac->exhausted()) close(k);
        continue;
      }
      // The RANSAC inliers, then more matches guided by the similarity.
      PointMatches matches(t.matches.size());
      const auto& inliers = t.ransac->inliers();
      for (std::size_t m = 0; m < t.slots.size(); ++m)
        if (inliers[m]) matches[t.slots[m]] = t.matches[t.slots[m]];
      if (region_mode) {
        // ORB-SLAM3's guided matching: the region's points (the reference and its covisible
        // keyframes) projected into the query with the RANSAC similarity.
        SearchByProjectionSim3(*keyframe, *S12 * geometry::Sim3(t.kf->pose()),
                               RegionPoints(t.kf, settings_.bow_candidate_covisibles), &matches,
                               settings_.region_guided_radius, matcher_);
        const int guided = CountMatches(matches);
        auto& record = records[t.record];
        record.guided_matches = std::max(record.guided_matches, guided);
        if (guided < settings_.region_min_guided_matches) {
          ++counts.few_guided;
          ++record.failed_optimisations;
          if (t.ransac->exhausted()) {
            open[k] = false;
            --remaining;
            record.outcome = "few_guided";
          }
          continue;
        }
      } else {
        SearchBySim3(*keyframe, *t.kf, &matches, *S12, settings_.sim3_search_radius, matcher_);
      }
      std::vector<std::size_t> slots;
      const auto corr = Sim3Correspondences(*keyframe, *t.kf, matches, settings_.ransac.chi2,
                                            &slots, region_mode);
      geometry::Sim3 S = *S12;
      std::vector<bool> kept(corr.size(), true);
      const int n =
          OptimizeSim3(corr, ProjectionOf(*keyframe), ProjectionOf(*t.kf), &S, &kept, optimization);
      if (n < settings_.min_sim3_inliers) {
        // This hypothesis failed; the candidate's RANSAC may still find another.
        ++counts.few_inliers;
        ++records[t.record].failed_optimisations;
        if (t.ransac->exhausted()) {
          // Counted once, as few inliers (ransac_failed counts exhausted searches without any).
          open[k] = false;
          --remaining;
          records[t.record].outcome = "few_inliers";
        }
        continue;
      }
      PointMatches verified(t.matches.size());
      for (std::size_t m = 0; m < slots.size(); ++m)
        if (kept[m]) verified[slots[m]] = matches[slots[m]];
      out.matched = t.kf;
      out.S_cw = S * geometry::Sim3(t.kf->pose());
      out.current_matches = std::move(verified);
      verified_record = &records[t.record];
      out.record.bow_matches = verified_record->bow_matches;
      out.record.sim3_inliers = n;
      out.record.source = verified_record->source;
    }
  }
  const auto release_all = [&](const std::shared_ptr<KeyFrame>& keep) {
    for (const auto& c : candidates)
      if (c.keyframe != keep) release(c.keyframe);
    for (const auto& kf : references)
      if (kf != keep) release(kf);
  };
  const auto publish = [&] {
    std::lock_guard lock(records_mutex_);
    counts_.few_bow_matches += counts.few_bow_matches;
    counts_.near_query += counts.near_query;
    counts_.few_guided += counts.few_guided;
    counts_.ransac_failed += counts.ransac_failed;
    counts_.few_inliers += counts.few_inliers;
    for (auto& r : records) candidate_records_.push_back(std::move(r));
  };
  if (!out.matched) {
    release_all(nullptr);
    publish();
    return out;
  }
  // The map points of the matched keyframe's neighbourhood, projected with the similarity.
  std::unordered_set<std::uint64_t> seen;
  auto neighbourhood = out.matched->covisibles();
  neighbourhood.push_back(out.matched);
  for (const auto& kf : neighbourhood) {
    for (const auto& p : kf->mapPoints()) {
      if (!p || p->isBad() || !seen.insert(p->id).second) continue;
      out.loop_points.push_back(p);
    }
  }
  SearchByProjectionSim3(*keyframe, out.S_cw, out.loop_points, &out.current_matches,
                         settings_.projection_radius, matcher_);
  int total = 0;
  for (const auto& p : out.current_matches) total += p != nullptr;
  out.record.projected_matches = total;
  const bool enough_matches =
      total >= settings_.low_texture.Threshold(settings_.min_projected_matches,
                                               settings_.low_texture.projected_fraction,
                                               verified_record->query_points);
  out.record.travel = keyFramePath(out.matched->id, keyframe->id);
  const CorrectionPlausibility correction =
      CheckCorrection(keyframe->pose(), ToSE3(out.S_cw), out.record.travel, settings_);
  out.record.correction_m = correction.moved;
  const bool implausible = !correction.plausible();
  // Computed for every verified similarity, so the statistics cover the rejected ones too.
  const CovisibleVerification covisible =
      VerifyInCovisibles(*keyframe, out.S_cw, out.loop_points, settings_.covisible, matcher_);
  LoopCandidateRecord& r = *verified_record;
  r.sim3_inliers = out.record.sim3_inliers;
  r.projected_matches = total;
  r.correction_m = out.record.correction_m;
  r.travel = out.record.travel;
  r.scale = out.S_cw.scale();
  r.rotation_deg = correction.rotation_deg;
  r.covisible_matches = covisible.matches;
  r.covisible_verified = covisible.verified;
  r.outcome = !enough_matches                     ? "few_projected"
              : !correction.translation_plausible ? "implausible"
              : !correction.rotation_plausible    ? "implausible_rotation"
              : !covisible.passed                 ? "not_in_covisibles"
                                                  : "accepted";
  spdlog::debug(
      "loop verified for keyframe {} with {}: {} projected matches, correction {:.2f} "
      "over a path of {:.2f}, {} of {} covisible keyframes verify: {}",
      keyframe->id, out.matched->id, total, out.record.correction_m, out.record.travel,
      covisible.verified, covisible.matches.size(), r.outcome);
  out.accepted = enough_matches && !implausible && covisible.passed;
  release_all(out.accepted ? out.matched : nullptr);
  if (!out.accepted) release(out.matched);
  {
    std::lock_guard lock(records_mutex_);
    counts_.few_projected += !enough_matches;
    counts_.implausible += enough_matches && !correction.translation_plausible;
    counts_.implausible_rotation +=
        enough_matches && correction.translation_plausible && !correction.rotation_plausible;
    counts_.not_in_covisibles += enough_matches && !implausible && !covisible.passed;
    counts_.accepted += out.accepted;
  }
  publish();
  return out;
}

double LoopClosing::keyFramePath(std::uint64_t first, std::uint64_t last) const {
  // Through the loops closed so far, not the whole trajectory by id (keyframe_path.h).
  return ShortestKeyFramePath(map_.keyFrames(), first, last);
}

void LoopClosing::correct(const std::shared_ptr<KeyFrame>& keyframe, LoopVerification& loop) {
  ThreadCpuTimer timer;
  // A global BA of an earlier loop is outdated now.
  stopGlobalBA();
  auto pause = mapping_.pause();
  std::unique_lock map_lock(map_.update_mutex);

  keyframe->updateConnections();
  auto connected = keyframe->covisibles();
  connected.push_back(keyframe);
  EssentialGraphInput graph;
  graph.loop_keyframe = loop.matched;
  graph.current_keyframe = keyframe;
  const geometry::SE3 T_wc = keyframe->inversePose();
  // How far back the corrected neighbourhood reaches: a neighbour as old as the loop's own
  // keyframes is moved by the query's correction too.
  loop.record.corrected_keyframes = 0;
  loop.record.oldest_corrected_frame = keyframe->frame_id;
  for (const auto& kf : connected) {
    if (kf->isBad()) continue;
    ++loop.record.corrected_keyframes;
    loop.record.oldest_corrected_frame = std::min(loop.record.oldest_corrected_frame, kf->frame_id);
    const geometry::SE3 T_iw = kf->pose();
    graph.non_corrected[kf->id] = geometry::Sim3(T_iw);
    // The neighbour keeps its pose relative to the query keyframe.
    graph.corrected[kf->id] = kf == keyframe ? loop.S_cw : geometry::Sim3(T_iw * T_wc) * loop.S_cw;
  }
  // Points and poses of the neighbourhood follow the correction.
  std::unordered_set<std::uint64_t> corrected_points;
  for (const auto& kf : connected) {
    if (kf->isBad()) continue;
    const geometry::Sim3& S_iw = graph.corrected.at(kf->id);
    const geometry::Sim3 S_wi = S_iw.inverse();
    const geometry::Sim3& S_iw_before = graph.non_corrected.at(kf->id);
    for (const auto& p : kf->mapPoints()) {
      if (!p || p->isBad() || !corrected_points.insert(p->id).second) continue;
      p->setPosition(S_wi * (S_iw_before * p->position()));
      p->updateNormalAndDepth();
      graph.corrected_point_reference[p->id] = kf->id;
    }
    kf->setPose(ToSE3(S_iw));
    kf->updateConnections();
  }
  // Loop fusion: the query's matched keypoints take the loop's points.
  int fused = 0;
  for (std::size_t i = 0; i < loop.current_matches.size(); ++i) {
    const auto& loop_point = loop.current_matches[i];
    if (!loop_point || loop_point->isBad()) continue;
    const auto current = keyframe->mapPoint(i);
    if (current && !current->isBad()) {
      if (current != loop_point) current->replace(loop_point, map_);
    } else {
      keyframe->addMapPoint(loop_point, i);
      loop_point->addObservation(keyframe, i);
      loop_point->computeDistinctiveDescriptor();
    }
    ++fused;
  }
  // SearchAndFuse: the loop's points into every corrected neighbour.
  for (const auto& kf : connected) {
    if (kf->isBad()) continue;
    const auto replace =
        FuseSim3(kf, graph.corrected.at(kf->id), loop.loop_points, settings_.fuse_radius, matcher_);
    for (std::size_t k = 0; k < replace.size(); ++k)
      if (replace[k] && !replace[k]->isBad() && !loop.loop_points[k]->isBad())
        replace[k]->replace(loop.loop_points[k], map_);
  }
  // The links the loop created.
  std::unordered_set<std::uint64_t> connected_ids;
  for (const auto& kf : connected) connected_ids.insert(kf->id);
  for (const auto& kf : connected) {
    if (kf->isBad()) continue;
    std::unordered_set<std::uint64_t> previous;
    for (const auto& n : kf->covisibles()) previous.insert(n->id);
    kf->updateConnections();
    auto& links = graph.loop_connections[kf->id];
    for (const auto& n : kf->covisibles())
      if (!previous.count(n->id) && !connected_ids.count(n->id)) links.insert(n->id);
  }
  const double correction_ms = timer.elapsedMs();

  ThreadCpuTimer graph_timer;
  EssentialGraphSettings eg;
  eg.min_weight = settings_.essential_min_weight;
  eg.solver = settings_.essential_solver;
  eg.update_threads = settings_.essential_update_threads;
  const auto graph_start = std::chrono::steady_clock::now();
  const EssentialGraphStats stats = OptimizeEssentialGraph(map_, graph, eg);
  loop.matched->addLoopEdge(keyframe);
  keyframe->addLoopEdge(loop.matched);
  const double graph_ms = graph_timer.elapsedMs();
  const double graph_wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - graph_start)
          .count();
  map_lock.unlock();
  pause.unlock();  // local mapping goes on; the global BA pauses it again to write its result

  LoopRecord& r = loop.record;
  r.query_keyframe = keyframe->id;
  r.matched_keyframe = loop.matched->id;
  r.query_frame = keyframe->frame_id;
  r.matched_frame = loop.matched->frame_id;
  r.query_timestamp = keyframe->timestamp;
  r.scale = loop.S_cw.scale();
  r.correction_ms = correction_ms;
  r.essential_graph_ms = graph_ms;
  r.essential_nodes = stats.nodes;
  r.essential_edges = stats.edges;
  correction_timing_.add(correction_ms);
  essential_timing_.add(graph_ms);
  spdlog::info(
      "loop: keyframe {} (frame {}) with keyframe {} (frame {}): {} BoW matches, {} Sim(3) "
      "inliers, {} projected matches, scale {:.3f}, moved {:.2f} over a path of {:.1f}, {} fused; "
      "correction {:.0f} ms, essential graph {:.0f} ms ({} nodes, {} edges, cost {:.3g} -> {:.3g} "
      "in {} "
      "iterations; graph {:.0f}, problem {:.0f}, solve {:.0f}, update {:.0f} ms; wall {:.0f} ms: "
      "solve {:.0f}, update {:.0f})",
      r.query_keyframe, r.query_frame, r.matched_keyframe, r.matched_frame, r.bow_matches,
      r.sim3_inliers, r.projected_matches, r.scale, r.correction_m, r.travel, fused, correction_ms,
      graph_ms, stats.nodes, stats.edges, stats.initial_cost, stats.final_cost, stats.iterations,
      stats.graph_ms, stats.problem_ms, stats.solve_ms, stats.update_ms, graph_wall_ms,
      stats.solve_wall_ms, stats.update_wall_ms);
  {
    std::lock_guard lock(records_mutex_);
    loops_.push_back(r);
  }
  any_loop_ = true;
  last_loop_keyframe_ = keyframe->id;
  if (settings_.global_ba) startGlobalBA(keyframe->id);
}

void LoopClosing::stopGlobalBA() {
  if (!gba_thread_.joinable()) return;
  gba_abort_ = true;
  gba_thread_.join();
}

void LoopClosing::startGlobalBA(std::uint64_t loop_id) {
  gba_abort_ = false;
  // Sequential runs stay reproducible: the global BA runs inline there.
  if (!thread_.joinable()) {
    runGlobalBA(loop_id);
    return;
  }
  gba_thread_ = std::thread([this, loop_id] { runGlobalBA(loop_id); });
}

void LoopClosing::runGlobalBA(std::uint64_t loop_id) {
  solveAndApplyGlobalBA(loop_id);
  // The solve's problem is freed now: give its pages back rather than keep them resident.
  ReturnFreedMemory();
}

void LoopClosing::solveAndApplyGlobalBA(std::uint64_t loop_id) {
  const auto start = std::chrono::steady_clock::now();
  const GlobalBAResult result =
      SolveGlobalBA(map_, settings_.global_ba_iterations, &gba_abort_, ba_);
  if (result.interrupted) {
    ++gba_interrupted_;
    spdlog::info("global BA after the loop at keyframe {} interrupted by a newer loop", loop_id);
    return;
  }
  {
    const auto pause = mapping_.pause();
    std::lock_guard lock(map_.update_mutex);
    ApplyGlobalBA(map_, result);
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  gba_timing_.add(ms);
  ++gba_finished_;
  spdlog::info(
      "global BA after the loop at keyframe {}: {} keyframes, {} points, {} observations, {:.0f} "
      "ms",
      loop_id, result.keyframes, result.points.size(), result.observations, ms);
}

}  // namespace hgi::slam
