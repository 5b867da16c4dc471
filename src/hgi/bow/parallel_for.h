#pragma once
// Splits [0, count) into one contiguous chunk per thread and runs fn(begin, end) on each;
// blocks until all are done. Runs inline when one thread is asked for or the range is small,
// so callers can use it unconditionally.

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace hgi::bow {

/// 0 -> the hardware's thread count (at least 1).
inline int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

template <class Fn>
void ParallelFor(std::size_t count, int threads, std::size_t min_per_thread, Fn&& fn) {
  const std::size_t by_size = min_per_thread > 0 ? count / min_per_thread : count;
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)),
                                              std::max<std::size_t>(by_size, 1));
  if (n <= 1) {
    fn(std::size_t{0}, count);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(n - 1);
  const std::size_t chunk = (count + n - 1) / n;
  for (std::size_t t = 1; t < n; ++t) {
    const std::size_t begin = std::min(count, t * chunk), end = std::min(count, begin + chunk);
    workers.emplace_back([&fn, begin, end] { fn(begin, end); });
  }
  fn(std::size_t{0}, std::min(count, chunk));
  for (std::thread& w : workers) w.join();
}

}  // namespace hgi::bow
