#include "hgi/util/timing_stats.h"

#include <algorithm>
#include <numeric>

namespace hgi {

void TimingStats::add(double ms) {
  std::lock_guard lock(mutex_);
  samples_.push_back(ms);
}

std::vector<double> TimingStats::samples() const {
  std::lock_guard lock(mutex_);
  return samples_;
}

TimingSummary TimingStats::summary() const {
  std::vector<double> s = samples();
  TimingSummary out;
  out.count = s.size();
  if (s.empty()) return out;
  std::sort(s.begin(), s.end());
  out.total_ms = std::accumulate(s.begin(), s.end(), 0.0);
  out.mean_ms = out.total_ms / static_cast<double>(s.size());
  const std::size_t n = s.size();
  out.median_ms = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
  out.p90_ms = s[std::min(n - 1, static_cast<std::size_t>(0.9 * static_cast<double>(n)))];
  out.max_ms = s.back();
  return out;
}

}  // namespace hgi
