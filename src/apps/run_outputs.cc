#include "apps/run_outputs.h"

#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "apps/run_report.h"
#include "hgi/io/trajectory.h"
#include "hgi/report/eval_plots.h"
#include "hgi/slam/closing/loop_closing.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/hgi/hgi_loop_source.h"
#include "hgi/slam/hgi/hgi_loop_thread.h"
#include "hgi/slam/mapping/local_mapping.h"
#include "hgi/slam/place/place_recognizer.h"
#include "hgi/util/error.h"

namespace hgi::apps {

namespace {

// docs/SLAM.md's rule for a false loop: its two frames more than 10 m apart by ground truth.
constexpr double kFalseLoopDistanceM = 10.0;

// The ground-truth distance between two frames of the sequence, when it has per-frame ground
// truth (docs/SLAM.md judges loops and relocalisations by it).
class GroundTruthDistance {
 public:
  explicit GroundTruthDistance(io::FrameSource& source)
      : gt_(source.groundTruth()),
        per_frame_(!gt_.empty() && source.groundTruthFrames().size() == source.size() &&
                   gt_.poses.size() == source.size()) {}
  std::optional<double> operator()(std::size_t a, std::size_t b) const {
    if (!per_frame_ || a >= gt_.poses.size() || b >= gt_.poses.size()) return std::nullopt;
    return (gt_.poses[a].pose.translation() - gt_.poses[b].pose.translation()).norm();
  }

 private:
  const io::Trajectory& gt_;
  bool per_frame_;
};

// The distance as a CSV field: empty without ground truth.
std::string CsvField(const std::optional<double>& distance) {
  if (!distance) return {};
  std::ostringstream field;
  field << *distance;
  return field.str();
}

io::Trajectory ToTrajectory(const std::vector<slam::TrajectoryPoint>& points, bool with_lost) {
  io::Trajectory t;
  for (const auto& p : points)
    if (with_lost || !p.lost) t.poses.push_back({p.timestamp, p.T_wc});
  return t;
}

nlohmann::json ToJson(const TimingSummary& s) {
  return {{"count", s.count},   {"mean_ms", s.mean_ms}, {"median_ms", s.median_ms},
          {"p90_ms", s.p90_ms}, {"max_ms", s.max_ms},   {"total_ms", s.total_ms}};
}

void WriteTrackingLog(const std::string& path, const std::vector<slam::FrameRecord>& records) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot write");
  out << "frame,timestamp,state,method,initial_matches,local_candidates,local_matches,inliers,"
         "keyframe,relocalized,map_reset,keypoints,orb_ms,track_ms,status\n";
  for (const auto& r : records) {
    std::string status = r.status;
    for (char& c : status)
      if (c == ',' || c == '"') c = ';';
    out << r.frame_id << ',' << std::fixed << r.timestamp << ',' << slam::ToString(r.state) << ','
        << r.method << ',' << r.initial_matches << ',' << r.local_candidates << ','
        << r.local_matches << ',' << r.inliers << ',' << r.keyframe << ',' << r.relocalized << ','
        << r.map_reset << ',' << r.keypoints << ',' << r.orb_ms << ',' << r.track_ms << ",\"" << status << "\"\n";
  }
}

// Every candidate keyframe tried for every lost frame; with per-frame ground truth also the
// true distance between the frame and the candidate's frame (docs/SLAM.md's rule: a
// relocalisation is false when it is more than 10 m).
void WriteRelocalizations(const std::string& path,
                          const std::vector<slam::RelocalizationAttempt>& attempts,
                          io::FrameSource& source) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot write");
  const GroundTruthDistance true_distance(source);
  out << "frame,keyframe,keyframe_frame,rank,candidates,bow_matches,pnp_inliers,"
         "optimised_inliers,final_inliers,local_map_inliers,outcome,ground_truth_distance_m\n";
  for (const auto& a : attempts) {
    out << a.frame_id << ',' << a.keyframe_id << ',' << a.keyframe_frame << ',' << a.rank << ','
        << a.candidates << ',' << a.bow_matches << ',' << a.pnp_inliers << ','
        << a.optimised_inliers << ',' << a.final_inliers << ',' << a.local_map_inliers << ','
        << a.outcome << ',';
    out << CsvField(true_distance(a.frame_id, a.keyframe_frame)) << '\n';
  }
}

std::optional<AteReport> ComputeRunAte(const io::Trajectory& estimate, io::FrameSource& source) {
  const io::Trajectory& gt = source.groundTruth();
  if (gt.empty() || estimate.size() < 3) return std::nullopt;
  try {
    eval::AssociationOptions options;
    options.reference_name = source.groundTruthPath();
    options.estimate_name = "trajectory";
    const eval::AssociatedTrajectories pairs = eval::AssociateByTimestamp(gt, estimate, options);
    if (pairs.size() < 3) return std::nullopt;
    const eval::AteResult ate = eval::ComputeAte(pairs);
    AteReport report;
    report.statistics = ate.statistics;
    report.pairs = pairs.size();
    report.length_m = pairs.reference.length();
    report.alignment = ate.alignment;
    report.reference = ate.reference;
    report.aligned_estimate = ate.aligned_estimate;
    return report;
  } catch (const InputError& e) {
    spdlog::warn("no ATE: {}", e.what());
    return std::nullopt;
  }
}

// Ground-truth distance of each loop's two frames, when the sequence has per-frame ground truth.
std::vector<std::optional<double>> LoopGroundTruthDistances(
    const std::vector<slam::LoopRecord>& loops, io::FrameSource& source) {
  const GroundTruthDistance true_distance(source);
  std::vector<std::optional<double>> distances;
  for (const auto& l : loops) distances.push_back(true_distance(l.query_frame, l.matched_frame));
  return distances;
}

// Accepted loops; with per-frame ground truth also the true distance of each pair.
void WriteLoops(const std::string& path, const std::vector<slam::LoopRecord>& loops,
                const std::vector<std::optional<double>>& distances) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot write");
  out << "query_keyframe,matched_keyframe,query_frame,matched_frame,query_timestamp,bow_matches,"
         "sim3_inliers,projected_matches,scale,correction_moved,keyframe_path,correction_ms,"
         "essential_graph_ms,essential_nodes,"
         "essential_edges,source,ground_truth_distance_m,detected_frame,confirmations\n";
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const auto& l = loops[i];
    out << l.query_keyframe << ',' << l.matched_keyframe << ',' << l.query_frame << ','
        << l.matched_frame << ',' << std::fixed << l.query_timestamp << ',' << l.bow_matches << ','
        << l.sim3_inliers << ',' << l.projected_matches << ',' << l.scale << ',' << l.correction_m
        << ',' << l.travel << ',' << l.correction_ms << ',' << l.essential_graph_ms << ','
        << l.essential_nodes << ',' << l.essential_edges << ',' << l.source << ',';
    if (distances[i]) out << *distances[i];
    out << ',' << l.detected_frame << ',' << l.confirmations << '\n';
  }
}

// Every try of a next keyframe to find a verified loop again (temporal confirmation), with the
// true distance of the trying keyframe to the matched one where there is ground truth.
void WriteLoopConfirmations(const std::string& path,
                            const std::vector<slam::LoopConfirmationRecord>& records,
                            io::FrameSource& source) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot write");
  const GroundTruthDistance true_distance(source);
  out << "keyframe,frame,detected_frame,matched_keyframe,matched_frame,projected,optimised,"
         "reprojected,keyframe_points,fused,rotation_deg,correction_moved,keyframe_path,outcome,"
         "ground_"
         "truth_distance_"
         "m\n";
  for (const auto& r : records)
    out << r.keyframe << ',' << r.frame << ',' << r.detected_frame << ',' << r.matched_keyframe
        << ',' << r.matched_frame << ',' << r.projected << ',' << r.optimised << ','
        << r.reprojected << ',' << r.keyframe_points << ',' << r.fused << ',' << r.rotation_deg
        << ',' << r.correction_m << ',' << r.travel << ',' << r.outcome << ','
        << CsvField(true_distance(r.frame, r.matched_frame)) << '\n';
}

// Every candidate that reached verification, with its statistics and outcome; with per-frame
// ground truth also the true distance of the pair (the input to choose verification
// thresholds offline).
void WriteLoopCandidates(const std::string& path,
                         const std::vector<slam::LoopCandidateRecord>& records,
                         io::FrameSource& source) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot write");
  const GroundTruthDistance true_distance(source);
  out << "query_keyframe,matched_keyframe,query_frame,matched_frame,score,source,query_points,"
         "matched_points,bow_matches,bow_matches_covisibles,reference_frame,guided_matches,failed_optimisations,sim3_inliers,"
         "projected_matches,correction_moved,keyframe_path,"
         "scale,rotation_deg,covisible_verified,covisible_matches,outcome,ground_truth_distance_"
         "m\n";
  for (const auto& r : records) {
    out << r.query_keyframe << ',' << r.matched_keyframe << ',' << r.query_frame << ','
        << r.matched_frame << ',' << r.score << ',' << r.source << ',' << r.query_points << ','
        << r.matched_points << ',' << r.bow_matches << ','
        << r.bow_matches_covisibles << ',' << r.reference_frame << ',' << r.guided_matches << ','
        << r.failed_optimisations << ',' << r.sim3_inliers << ',' << r.projected_matches << ','
        << r.correction_m << ',' << r.travel << ',' << r.scale << ',' << r.rotation_deg << ','
        << r.covisible_verified << ',';
    for (std::size_t i = 0; i < r.covisible_matches.size(); ++i)
      out << (i ? ";" : "") << r.covisible_matches[i];
    out << ',' << r.outcome << ',';
    out << CsvField(true_distance(r.query_frame, r.matched_frame)) << '\n';
  }
}

// Per keyframe left in the map at the end: its keypoints and the good map points it holds,
// all and those seen by 3 or more keyframes (how well the map's first keyframes are built up,
// which loops into the start of a sequence need: docs/SLAM.md, "The KITTI 07 revisit").
void WriteKeyFramePoints(const std::string& path, const slam::Map& map) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot write");
  out << "keyframe,frame,keypoints,map_points,map_points_3_observations\n";
  for (const auto& kf : map.keyFrames()) {
    if (kf->isBad()) continue;
    out << kf->id << ',' << kf->frame_id << ',' << kf->keypoints.size() << ','
        << kf->trackedMapPoints(1) << ',' << kf->trackedMapPoints(3) << '\n';
  }
}

// Per loop query, each keyframe sharing words with it and the stage of the ORB source that
// dropped it, with the ground-truth distance of the pair when the sequence has one.
void WriteLoopQueries(const std::string& path, const std::vector<slam::LoopQueryRecord>& records,
                      io::FrameSource& source) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot write");
  const GroundTruthDistance true_distance(source);
  out << "query_keyframe,query_frame,keyframe,frame,shared_words,most_shared,score,min_score,"
         "accumulated,stage,ground_truth_distance_m\n";
  for (const auto& r : records) {
    out << r.query_keyframe << ',' << r.query_frame << ',' << r.keyframe << ',' << r.frame << ','
        << r.shared_words << ',' << r.most_shared << ',' << r.score << ',' << r.min_score << ','
        << r.accumulated << ',' << r.stage << ',';
    out << CsvField(true_distance(r.query_frame, r.frame)) << '\n';
  }
}

// Every HGI frame's result and where each accepted match went: the inputs to tell why a
// revisit was missed (no HGI match, no keyframe near the match, or rejected by verification).
void WriteHgiDiagnostics(const std::string& frames_path, const std::string& matches_path,
                         const slam::HgiResults& results, const slam::HgiLoopSource* source) {
  std::ofstream frames(frames_path);
  if (!frames) throw InputError(frames_path, "cannot write");
  frames << "hgi_frame,timestamp,stored,accepted,match_frame,match_timestamp,score\n" << std::fixed;
  for (const auto& r : results.all()) {
    frames << r.frame << ',' << r.timestamp << ',' << r.stored << ',' << r.accepted << ',';
    if (r.accepted)
      frames << r.match_frame << ',' << r.match_timestamp << ',' << r.score;
    else
      frames << ",,";
    frames << '\n';
  }
  if (!source) return;
  std::ofstream matches(matches_path);
  if (!matches) throw InputError(matches_path, "cannot write");
  matches << "query_keyframe,query_frame,query_timestamp,hgi_frame,match_frame,match_timestamp,"
             "score,mapped,mapped_keyframe,mapped_frame,candidates\n"
          << std::fixed;
  for (const auto& h : source->handOns()) {
    matches << h.query_keyframe << ',' << h.query_frame << ',' << h.query_timestamp << ','
            << h.hgi_frame << ',' << h.match_frame << ',' << h.match_timestamp << ',' << h.score
            << ',' << h.mapped << ',';
    if (h.mapped)
      matches << h.mapped_keyframe << ',' << h.mapped_frame;
    else
      matches << ',';
    matches << ',' << h.candidates << '\n';
  }
}

// The mean per-thread times of the paper's Table V: tracking per frame, local mapping per
// keyframe, loop closing per keyframe it examined (detection, verification, correction and
// essential graph; the global BA runs in a thread of its own and is reported apart).
nlohmann::json PerThreadMeans(const slam::Tracking& tracking, const slam::LocalMapping& mapping,
                              const slam::LoopClosing* closing) {
  // A thread that timed nothing (no keyframe yet) has no mean: the key is left out.
  nlohmann::json means = nlohmann::json::object();
  const auto track = tracking.trackTiming().summary();
  if (track.count > 0) means["tracking_ms_per_frame"] = track.mean_ms;
  const auto map = mapping.timing().summary();
  if (map.count > 0) means["local_mapping_ms_per_keyframe"] = map.mean_ms;
  if (closing) {
    const auto detection = closing->detectionTiming().summary();
    const double total = detection.total_ms + closing->verificationTiming().summary().total_ms +
                         closing->correctionTiming().summary().total_ms +
                         closing->essentialGraphTiming().summary().total_ms;
    if (detection.count > 0)
      means["loop_closing_ms_per_keyframe"] = total / static_cast<double>(detection.count);
  }
  return means;
}

// Positions of the two frames of each loop on the aligned estimate, for the top view.
std::vector<report::LoopSegment> LoopSegments(const std::vector<slam::LoopRecord>& loops,
                                              const std::vector<std::optional<double>>& distances,
                                              const std::vector<slam::TrajectoryPoint>& frames,
                                              const geometry::Sim3& alignment) {
  std::map<std::uint64_t, Eigen::Vector3d> position;
  for (const auto& p : frames) position[p.frame_id] = alignment * p.T_wc.translation();
  std::vector<report::LoopSegment> segments;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const auto q = position.find(loops[i].query_frame);
    const auto m = position.find(loops[i].matched_frame);
    if (q == position.end() || m == position.end()) continue;
    segments.push_back(
        {q->second, m->second, !distances[i] || *distances[i] <= kFalseLoopDistanceM});
  }
  return segments;
}

}  // namespace

namespace {
std::string& StoredCommandLine() {
  static std::string line;
  return line;
}

std::string ShellQuoted(const std::string& arg) {
  if (!arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                            "0123456789_-.,/:=+@%") == std::string::npos)
    return arg;
  std::string quoted = "'";
  for (const char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}
}  // namespace

void SetCommandLine(const std::vector<std::string>& args) {
  std::string line;
  for (const auto& a : args) line += (line.empty() ? "" : " ") + ShellQuoted(a);
  StoredCommandLine() = line;
}

void SetCommandLineText(const std::string& line) { StoredCommandLine() = line; }

void SetCommandLine(int argc, const char* const* argv) {
  SetCommandLine(std::vector<std::string>(argv, argv + argc));
}

const std::string& CommandLine() { return StoredCommandLine(); }

double PeakMemoryMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
}

std::optional<AteReport> WriteRunOutputs(const std::string& dir, const slam::System& system,
                                         const std::vector<slam::FrameRecord>& records,
                                         io::FrameSource& source, const RunSummary& summary) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, "cannot create output folder: " + ec.message());
  const auto file = [&](const std::string& name) { return (fs::path(dir) / name).string(); };

  const auto frames = system.frameTrajectory();
  const auto keyframes = system.keyFrameTrajectory();
  const io::Trajectory tracked = ToTrajectory(frames, false);
  io::WriteTumTrajectory(file("trajectory.txt"), tracked);
  io::WriteTumTrajectory(file("keyframes.txt"), ToTrajectory(keyframes, true));
  const bool kitti = source.layout() == io::Layout::kKitti;
  if (kitti) {
    // Every frame from the first posed one on (lost frames repeat the last relative pose, as
    // ORB-SLAM2 writes them), with the matching slice of the ground truth for evo's kitti mode.
    io::Trajectory all = ToTrajectory(frames, true);
    all.has_timestamps = false;
    io::WriteKittiPoses(file("trajectory_kitti.txt"), all);
    io::Trajectory kf = ToTrajectory(keyframes, true);
    kf.has_timestamps = false;
    io::WriteKittiPoses(file("keyframes_kitti.txt"), kf);
    const auto& gt_frames = source.groundTruthFrames();
    if (!frames.empty() && gt_frames.size() == source.size()) {
      io::Trajectory gt_slice;
      gt_slice.has_timestamps = false;
      for (const auto& p : frames) gt_slice.poses.push_back(source.groundTruth().poses[p.frame_id]);
      io::WriteKittiPoses(file("ground_truth_kitti.txt"), gt_slice);
    }
  }
  // Frames of a withdrawn relocalisation's trial were reported tracked and are lost after all.
  std::vector<slam::FrameRecord> final_records = records;
  for (std::uint64_t id : system.tracking().withdrawnFrames()) {
    if (id >= final_records.size() || final_records[id].frame_id != id) continue;
    final_records[id].state = slam::TrackingState::kLost;
    final_records[id].method += " (withdrawn)";
    final_records[id].keyframe = false;
  }
  WriteTrackingLog(file("tracking.csv"), final_records);
  WriteKeyFramePoints(file("keyframe_points.csv"), system.map());
  WriteRelocalizations(file("relocalisations.csv"), system.tracking().relocalizationLog(), source);

  std::size_t tracked_frames = 0, lost_frames = 0, first_tracked = records.size();
  for (const auto& r : final_records) {
    if (r.state == slam::TrackingState::kOk) {
      ++tracked_frames;
      first_tracked = std::min<std::size_t>(first_tracked, r.frame_id);
    }
    if (r.state == slam::TrackingState::kLost) ++lost_frames;
  }
  const auto& tracking = system.tracking();
  const auto& mapping = system.localMapping();
  nlohmann::json timing;
  timing["tracking_thread_cpu_per_frame"] = ToJson(tracking.trackTiming().summary());
  timing["orb_extraction_cpu_per_frame"] = ToJson(tracking.orbTiming().summary());
  timing["local_mapping_thread_cpu_per_keyframe"] = ToJson(mapping.timing().summary());
  timing["local_bundle_adjustment_cpu"] = ToJson(mapping.bundleAdjustmentTiming().summary());
  const slam::LoopClosing* closing = system.loopClosing();
  const std::vector<slam::LoopRecord> loops =
      closing ? closing->loops() : std::vector<slam::LoopRecord>{};
  const auto distances = LoopGroundTruthDistances(loops, source);
  if (closing) {
    timing["loop_detection_cpu_per_keyframe"] = ToJson(closing->detectionTiming().summary());
    timing["loop_verification_cpu_per_query"] = ToJson(closing->verificationTiming().summary());
    timing["loop_correction_cpu"] = ToJson(closing->correctionTiming().summary());
    timing["loop_essential_graph_cpu"] = ToJson(closing->essentialGraphTiming().summary());
    timing["loop_global_ba_wall"] = ToJson(closing->globalBATiming().summary());
    WriteLoops(file("loops.csv"), loops, distances);
    WriteLoopCandidates(file("loop_candidates.csv"), closing->candidateRecords(), source);
    if (closing->confirmsLoops())
      WriteLoopConfirmations(file("loop_confirmations.csv"), closing->confirmationRecords(),
                             source);
    else
      fs::remove(file("loop_confirmations.csv"), ec);
    const auto queries = closing->queryRecords();
    if (!queries.empty())
      WriteLoopQueries(file("loop_queries.csv"), queries, source);
    else
      fs::remove(file("loop_queries.csv"), ec);
  } else {
    fs::remove(file("loop_queries.csv"), ec);
    fs::remove(file("loops.csv"), ec);  // an earlier run's loops must not pass for this run's
    fs::remove(file("loop_candidates.csv"), ec);
    fs::remove(file("loop_confirmations.csv"), ec);
  }
  if (const slam::HgiLoopThread* hgi = system.hgiThread()) {
    const slam::HgiThreadReport r = hgi->report();
    nlohmann::json stages = nlohmann::json::object();
    for (const auto& [name, s] : r.stages) stages[name] = ToJson(s);
    timing["hgi_thread_wall_per_triple"] = ToJson(r.per_triple);
    timing["hgi_thread_cpu_per_triple"] = ToJson(r.cpu);
    timing["hgi_triple_latency_wall"] = ToJson(r.latency);
    timing["hgi_stages_wall_per_triple"] = stages;
    WriteHgiDiagnostics(file("hgi_frames.csv"), file("hgi_matches.csv"), *hgi->results(),
                        system.hgiSource());
  } else {
    fs::remove(file("hgi_frames.csv"), ec);  // as loops.csv: no earlier run's files
    fs::remove(file("hgi_matches.csv"), ec);
  }
  timing["per_thread_mean_ms"] = PerThreadMeans(tracking, mapping, closing);
  timing["wall_seconds"] = summary.wall_seconds;
  timing["fps"] =
      summary.wall_seconds > 0 ? static_cast<double>(summary.frames) / summary.wall_seconds : 0.0;
  std::ofstream(file("timing.json")) << timing.dump(2) << "\n";

  const auto ate = ComputeRunAte(tracked, source);
  nlohmann::json j;
  j["sequence"] = summary.sequence;
  j["layout"] = summary.layout;
  j["calibration"] = summary.calibration;
  j["place_recognition"] = summary.place_recognition;
  j["loop_mode"] = summary.loop_mode;
  if (closing) {
    const auto c = closing->counts();
    int false_loops = 0, judged = 0;
    for (const auto& d : distances)
      if (d) ++judged, false_loops += *d > kFalseLoopDistanceM;
    j["loops"] = {{"accepted", loops.size()},
                  {"source", closing->sourceName()},
                  {"queries", c.queries},
                  {"queries_with_candidates", c.with_candidates},
                  {"candidates", c.candidates},
                  {"rejected_few_bow_matches", c.few_bow_matches},
                  {"rejected_near_query", c.near_query},
                  {"rejected_few_guided_matches", c.few_guided},
                  {"rejected_ransac", c.ransac_failed},
                  {"rejected_few_sim3_inliers", c.few_inliers},
                  {"rejected_few_projected_matches", c.few_projected},
                  {"rejected_implausible_correction", c.implausible},
                  {"rejected_implausible_rotation", c.implausible_rotation},
                  {"rejected_not_in_covisibles", c.not_in_covisibles},
                  {"verified_for_confirmation", c.pending},
                  {"rejected_unconfirmed", c.unconfirmed},
                  {"replaced_while_unconfirmed", c.replaced},
                  {"global_ba_finished", closing->globalBAsFinished()},
                  {"global_ba_interrupted", closing->globalBAsInterrupted()}};
    if (judged == static_cast<int>(loops.size())) {
      j["loops"]["false_by_ground_truth"] = false_loops;
      j["loops"]["false_loop_distance_m"] = kFalseLoopDistanceM;
    }
  }
  if (const slam::HgiLoopThread* hgi = system.hgiThread()) {
    const slam::HgiThreadReport r = hgi->report();
    j["hgi"] = {{"mode", r.mode},
                {"backends", r.backends},
                {"triples_processed", r.triples},
                {"skipped_triples", r.skipped_triples},
                {"max_queued_triples", r.max_queued_triples},
                {"queue_capacity_triples", r.queue_capacity},
                {"stored_frames", r.stored_frames},
                {"accepted", r.accepted},
                {"database_bytes", r.database_bytes},
                {"database_bytes_per_stored_frame", r.bytesPerStoredFrame()}};
    if (const auto* hgi_source = system.hgiSource()) {
      const auto c = hgi_source->counts();
      j["hgi"]["keyframe_queries_hgi"] = c.hgi_queries;
      j["hgi"]["keyframe_queries_orb_fallback"] = c.fallback_queries;
      j["hgi"]["matches_handed_on"] = c.hgi_matches;
      j["hgi"]["matches_without_keyframe"] = c.unmapped_matches;
    }
    if (closing) {
      int from_hgi = 0;
      for (const auto& l : closing->loops()) from_hgi += l.source == slam::kHgiSourceName;
      j["loops"]["accepted_from_hgi"] = from_hgi;
      j["loops"]["accepted_from_orb_fallback"] =
          static_cast<int>(closing->loops().size()) - from_hgi;
    }
  }
  j["sequential"] = summary.sequential;
  j["interrupted"] = summary.interrupted;
  j["frames_in_sequence"] = summary.frames_in_sequence;
  j["frames_processed"] = summary.frames;
  j["frames_tracked"] = tracked_frames;
  j["frames_lost"] = lost_frames;
  j["first_tracked_frame"] =
      first_tracked < records.size() ? static_cast<long>(first_tracked) : -1L;
  j["relocalizations"] = tracking.relocalizations();
  {
    std::map<std::string, int> outcomes;
    for (const auto& a : tracking.relocalizationLog())
      if (a.local_map_inliers >= 0 || a.outcome == "accepted") ++outcomes[a.outcome];
    j["relocalization_outcomes"] = outcomes;  // accepted ones: trusted, withdrawn, lost at once
    j["relocalization_withdrawn_frames"] = tracking.withdrawnFrames().size();
  }
  j["map_resets"] = tracking.resets();
  j["keyframes"] = system.map().numKeyFrames();
  j["keyframes_culled"] = mapping.keyframesCulled();
  j["map_points"] = system.map().numMapPoints();
  j["peak_memory_mb"] = summary.peak_memory_mb;
  if (ate) {
    j["ate"] = {{"rmse_m", ate->statistics.rmse},
                {"mean_m", ate->statistics.mean},
                {"median_m", ate->statistics.median},
                {"max_m", ate->statistics.max},
                {"pairs", ate->pairs},
                {"length_m", ate->length_m},
                {"rmse_percent_of_length", ate->percent()},
                {"alignment", "sim3"}};
  }
  j["command_line"] = summary.command_line;
  std::ofstream(file("summary.json")) << j.dump(2) << "\n";

  // The top view: ground truth and the aligned estimate when there is ground truth, the raw
  // estimate otherwise; a figure that cannot be drawn must not lose the files above.
  const std::string top_view = file("trajectory_top_view.png");
  // A short title that fits the figure: the sequence folder's name and layout.
  const std::string name =
      fs::path(summary.sequence).lexically_normal().filename().empty()
          ? fs::path(summary.sequence).lexically_normal().parent_path().filename().string()
          : fs::path(summary.sequence).lexically_normal().filename().string();
  const std::string title = name + " (" + summary.layout + "), --loop " + summary.loop_mode;
  try {
    if (ate) {
      report::SaveTrajectoryTopViewWithLoops(top_view, ate->reference, ate->aligned_estimate,
                                             LoopSegments(loops, distances, frames, ate->alignment),
                                             title + ": ground truth and aligned estimate",
                                             "ground truth", "estimate (Sim(3)-aligned)");
    } else {
      report::SaveTrajectoryTopViewWithLoops(
          top_view, io::Trajectory{}, tracked,
          LoopSegments(loops, distances, frames, geometry::Sim3()),
          title + ": estimate (no ground truth)", "", "estimate");
    }
  } catch (const std::exception& e) {
    spdlog::warn("no top view: {}", e.what());
  }
  WriteRunReport(dir, summary, j, timing, loops, distances);
  return ate;
}

}  // namespace hgi::apps
