#include "hgi/eval/loop_evaluation.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "hgi/util/error.h"

namespace hgi::eval {

std::string QuerySelection::Describe() const {
  switch (mode) {
    case Mode::kAll:
      return "all frames";
    case Mode::kListed:
      return "frames listed in the detections";
    case Mode::kStride:
      return "frames " + std::to_string(offset) + ", " + std::to_string(offset + stride) + ", " +
             std::to_string(offset + 2 * stride) + ", ...";
  }
  return "";
}

QuerySelection ParseQuerySelection(const std::string& text) {
  QuerySelection s;
  if (text == "all") return s;
  if (text == "listed") {
    s.mode = QuerySelection::Mode::kListed;
    return s;
  }
  const std::string prefix = "stride:";
  const auto bad = [&] {
    return InputError(
        "", "bad --queries '" + text + "' (expected all, listed, stride:N or stride:N:OFFSET)");
  };
  if (text.rfind(prefix, 0) != 0) throw bad();
  std::istringstream in(text.substr(prefix.size()));
  char colon = 0;
  if (!(in >> s.stride) || s.stride < 1) throw bad();
  if (in >> colon) {
    if (colon != ':' || !(in >> s.offset) || s.offset < 0 || s.offset >= s.stride) throw bad();
  }
  if (!in.eof() && in.peek() != EOF) throw bad();
  s.mode = QuerySelection::Mode::kStride;
  return s;
}

std::vector<std::size_t> SelectQueries(const QuerySelection& selection, std::size_t frame_count,
                                       const std::vector<LoopDetection>& detections) {
  std::vector<std::size_t> queries;
  switch (selection.mode) {
    case QuerySelection::Mode::kAll:
      for (std::size_t i = 0; i < frame_count; ++i) queries.push_back(i);
      break;
    case QuerySelection::Mode::kStride:
      for (std::size_t i = static_cast<std::size_t>(selection.offset); i < frame_count;
           i += static_cast<std::size_t>(selection.stride))
        queries.push_back(i);
      break;
    case QuerySelection::Mode::kListed: {
      std::set<std::size_t> listed;
      for (const auto& d : detections)
        if (static_cast<std::size_t>(d.query) < frame_count)
          listed.insert(static_cast<std::size_t>(d.query));
      queries.assign(listed.begin(), listed.end());
      break;
    }
  }
  return queries;
}

namespace {

struct Candidate {
  double score;
  bool correct;
};

PrecisionRecall Measure(const std::vector<Candidate>& candidates, std::size_t positives,
                        double threshold) {
  PrecisionRecall pr;
  pr.threshold = threshold;
  pr.positives = positives;
  for (const auto& c : candidates) {
    if (c.score < threshold) continue;
    (c.correct ? pr.true_positives : pr.false_positives) += 1;
  }
  const std::size_t accepted = pr.true_positives + pr.false_positives;
  pr.precision = accepted ? static_cast<double>(pr.true_positives) / accepted : 1.0;
  pr.recall = positives ? static_cast<double>(pr.true_positives) / positives : 0.0;
  const double sum = pr.precision + pr.recall;
  pr.f1 = sum > 0 ? 2 * pr.precision * pr.recall / sum : 0.0;
  return pr;
}

}  // namespace

LoopEvaluation EvaluateLoops(const std::vector<LoopDetection>& detections,
                             const LoopGroundTruth& ground_truth, const QuerySelection& selection,
                             double threshold) {
  const long frames = static_cast<long>(ground_truth.size());
  for (const auto& d : detections)
    if (d.query >= frames || d.match >= frames)
      throw InputError("", "detection on line " + std::to_string(d.line) + " names frame " +
                               std::to_string(std::max(d.query, d.match)) +
                               " but the ground truth has " + std::to_string(frames) + " frames");

  LoopEvaluation ev;
  ev.rule = ground_truth.rule();
  const std::vector<std::size_t> queries =
      SelectQueries(selection, ground_truth.size(), detections);
  ev.queries = queries.size();
  const std::set<std::size_t> evaluated(queries.begin(), queries.end());
  std::size_t positives = 0;
  for (std::size_t q : queries) positives += ground_truth.HasLoop(q);

  // Best candidate per evaluated query (the first listed wins a tie).
  std::map<long, const LoopDetection*> best;
  for (const auto& d : detections) {
    if (!d.has_candidate()) continue;
    if (!evaluated.count(static_cast<std::size_t>(d.query))) {
      ++ev.ignored_detections;
      continue;
    }
    auto [it, inserted] = best.emplace(d.query, &d);
    if (!inserted) {
      ++ev.ignored_detections;
      if (d.score > it->second->score) it->second = &d;
    }
  }
  std::vector<Candidate> candidates;
  std::size_t same_direction_true_positives = 0;  // at the threshold, as Measure counts them
  for (const auto& [query, d] : best) {
    const bool correct = ground_truth.IsLoopPair(query, d->match);
    candidates.push_back({d->score, correct});
    if (correct && d->score >= threshold &&
        ground_truth.HasSameDirectionLoop(static_cast<std::size_t>(query)))
      ++same_direction_true_positives;
  }
  ev.queries_with_candidate = candidates.size();

  ev.at_threshold = Measure(candidates, positives, threshold);
  if (ground_truth.HasDirections()) {
    SameDirectionRecall same;
    same.max_angle_deg = ev.rule.same_direction_deg;
    for (std::size_t q : queries) same.positives += ground_truth.HasSameDirectionLoop(q);
    same.true_positives = same_direction_true_positives;
    same.recall = same.positives ? static_cast<double>(same.true_positives) / same.positives : 0.0;
    same.reachable = positives ? static_cast<double>(same.positives) / positives : 0.0;
    ev.same_direction = same;
  }

  std::vector<double> scores;
  for (const auto& c : candidates) scores.push_back(c.score);
  std::sort(scores.begin(), scores.end(), std::greater<double>());
  scores.erase(std::unique(scores.begin(), scores.end()), scores.end());
  for (double s : scores) {
    ev.curve.push_back(Measure(candidates, positives, s));
    const auto& p = ev.curve.back();
    if (p.false_positives == 0 && p.recall > ev.max_recall_at_full_precision) {
      ev.max_recall_at_full_precision = p.recall;
      ev.threshold_at_max_recall = s;
    }
  }
  return ev;
}

}  // namespace hgi::eval
