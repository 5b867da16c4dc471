#pragma once
// Samples of a duration (ms) with mean, median and percentiles; thread-safe so that one
// thread may record while another reads a summary.

#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

namespace hgi {

struct TimingSummary {
  std::size_t count = 0;
  double mean_ms = 0, median_ms = 0, p90_ms = 0, max_ms = 0, total_ms = 0;
};

class TimingStats {
 public:
  void add(double ms);
  TimingSummary summary() const;
  std::vector<double> samples() const;

 private:
  mutable std::mutex mutex_;
  std::vector<double> samples_;
};

}  // namespace hgi
