#pragma once
// CPU time of the calling thread (clock_gettime(CLOCK_THREAD_CPUTIME_ID)): what a pipeline
// stage costs, independent of other threads and of time spent waiting.

#include <time.h>

namespace hgi {

inline double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Milliseconds of this thread's CPU time since construction or the last restart().
class ThreadCpuTimer {
 public:
  ThreadCpuTimer() : start_(ThreadCpuSeconds()) {}
  void restart() { start_ = ThreadCpuSeconds(); }
  double elapsedMs() const { return 1e3 * (ThreadCpuSeconds() - start_); }

 private:
  double start_;
};

}  // namespace hgi
