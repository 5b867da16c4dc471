#include "hgi/slam/hgi/hgi_results.h"

#include <algorithm>
#include <stdexcept>

namespace hgi::slam {

namespace {

// First result with timestamp >= t (or > t when `strictly`).
std::vector<HgiFrameResult>::const_iterator FirstFrom(const std::vector<HgiFrameResult>& results,
                                                      double t, bool strictly) {
  return std::partition_point(results.begin(), results.end(), [&](const HgiFrameResult& r) {
    return strictly ? r.timestamp <= t : r.timestamp < t;
  });
}

}  // namespace

void HgiResults::add(const HgiFrameResult& result) {
  std::lock_guard lock(mutex_);
  if (!results_.empty() && result.timestamp < results_.back().timestamp)
    throw std::logic_error("HgiResults: timestamps out of order");
  results_.push_back(result);
}

std::vector<HgiFrameResult> HgiResults::acceptedBetween(double after, double until) const {
  std::lock_guard lock(mutex_);
  std::vector<HgiFrameResult> out;
  for (auto it = FirstFrom(results_, after, true); it != results_.end() && it->timestamp <= until; ++it)
    if (it->accepted) out.push_back(*it);
  return out;
}

bool HgiResults::storedWithin(double from, double to) const {
  std::lock_guard lock(mutex_);
  for (auto it = FirstFrom(results_, from, false); it != results_.end() && it->timestamp <= to; ++it)
    if (it->stored) return true;
  return false;
}

std::size_t HgiResults::size() const {
  std::lock_guard lock(mutex_);
  return results_.size();
}

std::vector<HgiFrameResult> HgiResults::all() const {
  std::lock_guard lock(mutex_);
  return results_;
}

}  // namespace hgi::slam
