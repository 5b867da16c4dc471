#pragma once
// JSON forms of the evaluation results, for `hgi_slam eval ... --json FILE` and reports.

#include <string>

#include <nlohmann/json.hpp>

#include "hgi/eval/ate.h"
#include "hgi/eval/loop_evaluation.h"
#include "hgi/eval/rpe.h"

namespace hgi::report {

nlohmann::json ToJson(const eval::ErrorStatistics& statistics);
nlohmann::json ToJson(const geometry::Sim3& transform);
/// Statistics, alignment and the per-pair errors with their timestamps.
nlohmann::json ToJson(const eval::AteResult& result);
/// Statistics, alignment, the pairs and their errors.
nlohmann::json ToJson(const eval::RpeResult& result);
nlohmann::json ToJson(const eval::LoopRule& rule);
nlohmann::json ToJson(const eval::PrecisionRecall& pr);
/// Counts, the result at the threshold, the maximum recall at 100% precision and the PR curve.
nlohmann::json ToJson(const eval::LoopEvaluation& evaluation);

/// Writes `value` indented; throws InputError when the file cannot be written.
void WriteJson(const std::string& path, const nlohmann::json& value);

}  // namespace hgi::report
