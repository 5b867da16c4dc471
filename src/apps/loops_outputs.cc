#include "apps/loops_outputs.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

#include "hgi/util/error.h"

namespace hgi::apps {

namespace {

std::ofstream OpenCsv(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot open for writing");
  return out;
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return 0;
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// The report's stages as sums of the extractor's stage names.
const std::vector<std::pair<std::string, std::vector<std::string>>>& GroupedStages() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> groups = {
      {"superpoint (3 frames)", {"superpoint_inference", "superpoint_postprocess", "sift"}},
      {"diversity filter + triple merge", {"diversity_filter", "triple_merge"}},
      {"saliency", {"saliency_model"}},
      {"salient keypoints + descriptors", {"salient_keypoints", "salient_descriptors"}},
      {"bow transform (geometric + salient)", {"bow_geometric", "bow_salient"}},
      // Only with Loop.verify.geometricWidth > 0 (0 ms otherwise).
      {"verification set (centre frame)", {"verification_set"}},
  };
  return groups;
}

}  // namespace

void WriteQueriesCsv(const std::string& path, const std::vector<loop::LoopQuery>& queries,
                     const std::vector<loop::LoopWordsRecord>& records) {
  if (records.size() != queries.size())
    throw std::logic_error("WriteQueriesCsv: one record per query");
  auto out = OpenCsv(path);
  out << "query_frame,match_frame,score,geometric_score,salient_score,geometric_distance,"
         "salient_distance,eligible,accepted,stored,similarity_to_last_stored,inliers,"
         "verified_candidates,homography_inliers,matches,geometric_inliers,geometric_points\n";
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const loop::LoopQuery& q = queries[i];
    out << q.frame << ',' << q.match << ',' << Number(q.score) << ',' << Number(q.geometric_score)
        << ',' << Number(q.salient_score) << ',' << Number(q.geometric_distance) << ','
        << Number(q.salient_distance) << ',' << q.eligible << ',' << q.accepted << ',' << q.stored
        << ',' << Number(q.similarity_to_last_stored) << ',' << q.inliers << ','
        << q.verified_candidates << ',' << q.homography_inliers << ',' << q.matches << ','
        << q.geometric_inliers << ',' << records[i].words.features.points.size() << '\n';
  }
  if (!out) throw InputError(path, "write failed");
}

void WriteCandidatesCsv(const std::string& path, const std::vector<loop::LoopQuery>& queries) {
  auto out = OpenCsv(path);
  out << "query_frame,rank,match_frame,score,geometric_inliers,matches,inliers,passed\n";
  for (const auto& q : queries)
    for (std::size_t rank = 0; rank < q.checks.size(); ++rank) {
      const loop::CandidateCheck& c = q.checks[rank];
      out << q.frame << ',' << rank << ',' << c.match << ',' << Number(c.score) << ','
          << c.geometric_inliers << ',' << c.matches << ',' << c.inliers << ',' << c.passed << '\n';
    }
  if (!out) throw InputError(path, "write failed");
}

void WriteLoopsCsv(const std::string& path, const std::vector<loop::LoopQuery>& queries) {
  auto out = OpenCsv(path);
  out << "query_frame,match_frame,score\n";
  for (const auto& q : queries)
    if (q.accepted) out << q.frame << ',' << q.match << ',' << Number(q.score) << '\n';
  if (!out) throw InputError(path, "write failed");
}

void WriteTimingCsv(const std::string& path, const std::vector<loop::LoopWordsRecord>& records,
                    const std::vector<ModeRun>& runs) {
  std::vector<std::string> stages;
  for (const auto& r : records)
    for (const auto& [stage, ms] : r.times.stages())
      if (std::find(stages.begin(), stages.end(), stage) == stages.end()) stages.push_back(stage);
  auto out = OpenCsv(path);
  out << "frame";
  for (const auto& s : stages) out << ',' << s;
  for (const auto& run : runs) out << ",query_" << loop::ToString(run.mode);
  out << '\n';
  for (std::size_t i = 0; i < records.size(); ++i) {
    out << records[i].words.frame;
    for (const auto& s : stages) out << ',' << Number(records[i].times.ms(s));
    for (const auto& run : runs) out << ',' << Number(i < run.query_ms.size() ? run.query_ms[i] : 0);
    out << '\n';
  }
  if (!out) throw InputError(path, "write failed");
}

nlohmann::json TimingJson(const std::vector<loop::LoopWordsRecord>& records,
                          const std::vector<ModeRun>& runs) {
  const std::size_t first = records.size() > 1 ? 1 : 0;
  const auto summary = [](const std::vector<double>& v) {
    return nlohmann::json{{"mean_ms", Mean(v)}, {"median_ms", Median(v)}};
  };
  nlohmann::json stages = nlohmann::json::object();
  std::map<std::string, std::vector<double>> by_stage;
  for (std::size_t i = first; i < records.size(); ++i)
    for (const auto& [stage, ms] : records[i].times.stages()) by_stage[stage].push_back(ms);
  for (const auto& [stage, v] : by_stage) stages[stage] = summary(v);
  nlohmann::json grouped = nlohmann::json::object();
  std::vector<double> hgi_total(records.size() - first, 0.0);
  for (const auto& [name, parts] : GroupedStages()) {
    std::vector<double> v;
    for (std::size_t i = first; i < records.size(); ++i) {
      double sum = 0;
      for (const auto& p : parts) sum += records[i].times.ms(p);
      v.push_back(sum);
      hgi_total[i - first] += sum;
    }
    grouped[name] = summary(v);
  }
  for (const auto& run : runs) {
    std::vector<double> v(run.query_ms.begin() + static_cast<long>(std::min(first, run.query_ms.size())),
                          run.query_ms.end());
    grouped["query + scoring, " + loop::ToString(run.mode)] = summary(v);
    std::vector<double> verification;
    for (std::size_t i = first; i < run.queries.size(); ++i)
      verification.push_back(run.queries[i].times.ms("verification"));
    grouped["verification (part of the " + loop::ToString(run.mode) + " query)"] =
        summary(verification);
    if (run.mode == loop::LoopMode::kHgi) {
      std::vector<double> fusion;
      for (std::size_t i = first; i < run.queries.size(); ++i)
        fusion.push_back(run.queries[i].times.ms("fusion"));
      grouped["fusion (part of the hgi query)"] = summary(fusion);
      for (std::size_t i = 0; i < v.size() && i < hgi_total.size(); ++i) hgi_total[i] += v[i];
    }
  }
  return {{"hgi_frames", records.size()},
          {"frames_summarised", records.size() - first},
          {"stages", stages},
          {"report_stages", grouped},
          {"hgi_total_per_triple", summary(hgi_total)}};
}

std::vector<eval::LoopDetection> DetectionsOf(const std::vector<loop::LoopQuery>& queries) {
  std::vector<eval::LoopDetection> out;
  out.reserve(queries.size());
  for (const auto& q : queries) {
    eval::LoopDetection d;
    d.query = static_cast<long>(q.frame);
    d.match = q.eligible ? q.match : -1;
    d.score = q.eligible ? q.score : 0;
    out.push_back(d);
  }
  return out;
}

std::string MarkdownTable(const std::string& sequence, const std::vector<ModeEvaluation>& evs,
                          bool frame_gap_only) {
  const auto rule = [&](const ModeEvaluation& e) -> const eval::LoopEvaluation& {
    return frame_gap_only ? e.gap_only : e.travel;
  };
  std::string header = "| sequence | loop queries |", separator = "| --- | --- |", row;
  char buf[96];
  std::snprintf(buf, sizeof(buf), "| %s | %zu |", sequence.c_str(),
                evs.empty() ? std::size_t{0} : rule(evs.front()).at_threshold.positives);
  row = buf;
  for (const auto& e : evs) {
    const std::string m = loop::ToString(e.mode);
    header += " " + m + " P | " + m + " R |";
    separator += " --- | --- |";
    const auto& p = rule(e).at_threshold;
    std::snprintf(buf, sizeof(buf), " %.1f | %.1f |", 100 * p.precision, 100 * p.recall);
    row += buf;
  }
  for (const auto& e : evs) {
    if (e.mode != loop::LoopMode::kHgi) continue;
    header += " hgi max R at 100% P |";
    separator += " --- |";
    std::snprintf(buf, sizeof(buf), " %.1f |", 100 * rule(e).max_recall_at_full_precision);
    row += buf;
    // How much of the recall a view-matching detector can reach (revisits seen the same way).
    if (const auto& same = rule(e).same_direction) {
      header += " loop queries seen the same way | hgi R over them |";
      separator += " --- | --- |";
      std::snprintf(buf, sizeof(buf), " %zu (%.1f%%) | %.1f |", same->positives,
                    100 * same->reachable, 100 * same->recall);
      row += buf;
    }
  }
  return header + "\n" + separator + "\n" + row + "\n";
}

}  // namespace hgi::apps
