#include "hgi/loop/fusion.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hgi/util/error.h"

namespace hgi::loop {

double FusionKernel(double x) {
  if (x <= 0.0) return 1.0;
  return 1.0 - std::exp(-1.0 / x);
}

double FuseDistances(double salient_distance, double geometric_distance, const FusionSettings& s) {
  return FusionKernel(std::abs(salient_distance - geometric_distance)) *
         FusionKernel(s.salient_weight * salient_distance + s.geometric_weight * geometric_distance);
}

double ScoreToDistance(double score, double normaliser) {
  if (normaliser <= 0.0) return 1.0;
  return 1.0 - std::clamp(score / normaliser, 0.0, 1.0);
}

NormaliserKind ParseNormaliserKind(const std::string& name) {
  if (name == "constant") return NormaliserKind::kConstant;
  if (name == "previous") return NormaliserKind::kPreviousFrame;
  if (name == "quantile") return NormaliserKind::kRunningQuantile;
  throw InputError("", "unknown score normaliser '" + name + "' (constant, previous or quantile)");
}

std::string ToString(NormaliserKind kind) {
  switch (kind) {
    case NormaliserKind::kConstant: return "constant";
    case NormaliserKind::kPreviousFrame: return "previous";
    case NormaliserKind::kRunningQuantile: return "quantile";
  }
  return "unknown";
}

ScoreNormaliser::ScoreNormaliser(const NormaliserSettings& settings) : settings_(settings) {}

double ScoreNormaliser::normaliser(double previous_frame_score) const {
  switch (settings_.kind) {
    case NormaliserKind::kConstant: return settings_.constant;
    case NormaliserKind::kPreviousFrame:
      return previous_frame_score < 0 ? settings_.constant : std::max(previous_frame_score, settings_.min_normaliser);
    case NormaliserKind::kRunningQuantile: {
      if (recent_best_.empty()) return settings_.constant;
      std::vector<double> v(recent_best_.begin(), recent_best_.end());
      const auto k = static_cast<std::size_t>(std::floor(settings_.quantile * static_cast<double>(v.size() - 1)));
      std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
      return std::max(v[k], settings_.min_normaliser);
    }
  }
  return settings_.constant;
}

void ScoreNormaliser::observeBestScore(double score) {
  recent_best_.push_back(score);
  while (recent_best_.size() > settings_.window) recent_best_.pop_front();
}

}  // namespace hgi::loop
