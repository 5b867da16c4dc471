#pragma once
// Wall-clock time per named processing stage, for per-stage reports (JSON summaries,
// benchmarks). A stage that runs several times per record accumulates its time.

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace hgi {

class StageTimes {
 public:
  /// Adds `ms` to stage `name` (created in first-use order).
  void add(const std::string& name, double ms) {
    for (auto& [stage, total] : stages_) {
      if (stage == name) {
        total += ms;
        return;
      }
    }
    stages_.emplace_back(name, ms);
  }
  void merge(const StageTimes& other) {
    for (const auto& [stage, ms] : other.stages_) add(stage, ms);
  }
  /// Milliseconds spent in `name`, 0 when it never ran.
  double ms(const std::string& name) const {
    for (const auto& [stage, total] : stages_)
      if (stage == name) return total;
    return 0;
  }
  double totalMs() const {
    double sum = 0;
    for (const auto& entry : stages_) sum += entry.second;
    return sum;
  }
  const std::vector<std::pair<std::string, double>>& stages() const { return stages_; }

 private:
  std::vector<std::pair<std::string, double>> stages_;
};

/// Adds the time from construction to destruction to one stage of a StageTimes (if given).
class ScopedStage {
 public:
  ScopedStage(StageTimes* times, std::string name)
      : times_(times), name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}
  ~ScopedStage() {
    if (!times_) return;
    const auto elapsed = std::chrono::steady_clock::now() - start_;
    times_->add(name_, std::chrono::duration<double, std::milli>(elapsed).count());
  }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  StageTimes* times_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace hgi
