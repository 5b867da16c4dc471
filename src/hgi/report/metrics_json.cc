#include "hgi/report/metrics_json.h"

#include <fstream>

#include "hgi/util/error.h"

namespace hgi::report {

nlohmann::json ToJson(const eval::ErrorStatistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"sse", s.sse},       {"count", s.count}};
}

nlohmann::json ToJson(const geometry::Sim3& T) {
  const Eigen::Quaterniond& q = T.rotation();
  const Eigen::Vector3d& t = T.translation();
  return {{"scale", T.scale()},
          {"translation", {t.x(), t.y(), t.z()}},
          {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

nlohmann::json ToJson(const eval::AteResult& r) {
  return {{"statistics", ToJson(r.statistics)},
          {"alignment", ToJson(r.alignment)},
          {"timestamps", r.timestamps},
          {"errors", r.errors}};
}

nlohmann::json ToJson(const eval::RpeResult& r) {
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& [i, j] : r.pairs) pairs.push_back({i, j});
  return {{"statistics", ToJson(r.statistics)},
          {"alignment", ToJson(r.alignment)},
          {"pairs", pairs},
          {"errors", r.errors}};
}

nlohmann::json ToJson(const eval::LoopRule& rule) {
  return {{"radius_m", rule.radius},
          {"min_gap_frames", rule.min_gap},
          {"min_travel_m", rule.min_travel},
          {"same_direction_deg", rule.same_direction_deg}};
}

nlohmann::json ToJson(const eval::PrecisionRecall& pr) {
  return {{"threshold", pr.threshold},
          {"true_positives", pr.true_positives},
          {"false_positives", pr.false_positives},
          {"positives", pr.positives},
          {"precision", pr.precision},
          {"recall", pr.recall},
          {"f1", pr.f1}};
}

nlohmann::json ToJson(const eval::LoopEvaluation& ev) {
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& p : ev.curve) curve.push_back(ToJson(p));
  nlohmann::json same_direction;  // null when the ground truth had no viewing directions
  if (ev.same_direction)
    same_direction = {{"max_angle_deg", ev.same_direction->max_angle_deg},
                      {"positives", ev.same_direction->positives},
                      {"true_positives", ev.same_direction->true_positives},
                      {"recall", ev.same_direction->recall},
                      {"reachable_recall", ev.same_direction->reachable}};
  return {{"rule", ToJson(ev.rule)},
          {"queries", ev.queries},
          {"queries_with_candidate", ev.queries_with_candidate},
          {"ignored_detections", ev.ignored_detections},
          {"at_threshold", ToJson(ev.at_threshold)},
          {"max_recall_at_100_precision", ev.max_recall_at_full_precision},
          {"threshold_at_max_recall", ev.threshold_at_max_recall},
          {"same_direction", same_direction},
          {"pr_curve", curve}};
}

void WriteJson(const std::string& path, const nlohmann::json& value) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot open for writing");
  out << value.dump(2) << '\n';
  out.flush();
  if (!out) throw InputError(path, "write failed");
}

}  // namespace hgi::report
