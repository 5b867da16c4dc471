#pragma once
// The files `hgi_slam loops` writes: per mode the queries (best candidate, score, per-model
// scores and distances) and the accepted loops as CSV, the per-frame timing, and with ground
// truth the evaluation (JSON), the PR curves of all modes (PNG) and a markdown table.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hgi/eval/loop_evaluation.h"
#include "hgi/loop/loop_detector.h"
#include "hgi/loop/loop_words.h"

namespace hgi::apps {

struct ModeRun {
  loop::LoopMode mode;
  double threshold = 0;
  std::vector<loop::LoopQuery> queries;
  std::vector<double> query_ms;  ///< process() time per query
  std::size_t stored = 0;
};

/// query_frame,match_frame,score,geometric_score,salient_score,geometric_distance,
/// salient_distance,eligible,accepted,stored,similarity_to_last_stored,inliers,
/// verified_candidates,homography_inliers,matches,geometric_inliers,geometric_points: one row
/// per query; `records` are the queries' words in the same order, whose geometric_points is
/// the size of the query's verification set (the merged SuperPoint set; 0 without
/// verification), what Loop.verify.minGeometricPoints compares.
void WriteQueriesCsv(const std::string& path, const std::vector<loop::LoopQuery>& queries,
                     const std::vector<loop::LoopWordsRecord>& records);
/// query_frame,rank,match_frame,score,geometric_inliers,matches,inliers,passed: every
/// verified candidate of every query, in the order verified (rank 0: the best score).
void WriteCandidatesCsv(const std::string& path, const std::vector<loop::LoopQuery>& queries);
/// query_frame,match_frame,score of the accepted loops.
void WriteLoopsCsv(const std::string& path, const std::vector<loop::LoopQuery>& queries);
/// One row per HGI frame: frame, each feature stage and each mode's query time (ms).
void WriteTimingCsv(const std::string& path, const std::vector<loop::LoopWordsRecord>& records,
                    const std::vector<ModeRun>& runs);
/// Mean and median per stage over the HGI frames after the first (its times hold the
/// networks' set-up), with the grouped stages of the report and the HGI total per triple.
nlohmann::json TimingJson(const std::vector<loop::LoopWordsRecord>& records,
                          const std::vector<ModeRun>& runs);

/// Detections for the evaluation: each query's best candidate when it passed every check
/// but the threshold, else no candidate.
std::vector<eval::LoopDetection> DetectionsOf(const std::vector<loop::LoopQuery>& queries);

struct ModeEvaluation {
  loop::LoopMode mode;
  eval::LoopEvaluation travel;    ///< DESIGN.md's rule (travel condition)
  eval::LoopEvaluation gap_only;  ///< the literature's frame-gap-only rule
};

/// The paper's Table I-II layout for one sequence: precision and recall per mode, and HGI's
/// maximum recall at 100% precision, under the travel rule or the frame-gap-only rule.
std::string MarkdownTable(const std::string& sequence, const std::vector<ModeEvaluation>& evaluations,
                          bool frame_gap_only = false);

}  // namespace hgi::apps
