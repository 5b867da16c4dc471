#include "hgi/util/progress.h"

#include <unistd.h>

#include <cstdio>

namespace hgi {

ProgressBar::ProgressBar(std::string label, std::size_t total, double min_interval)
    : label_(std::move(label)), total_(total), min_interval_(min_interval), tty_(isatty(STDERR_FILENO) != 0) {
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

ProgressBar::~ProgressBar() {
  if (!finished_ && done_ > 0) finish();
}

void ProgressBar::update(std::size_t done, const std::string& status) {
  done_ = done;
  status_ = status;
  const auto now = std::chrono::steady_clock::now();
  if (tty_ && std::chrono::duration<double>(now - last_draw_).count() >= min_interval_) {
    last_draw_ = now;
    draw(false);
  }
}

void ProgressBar::finish(const std::string& status) {
  if (finished_) return;
  if (!status.empty()) status_ = status;
  finished_ = true;
  draw(true);
}

void ProgressBar::draw(bool final_line) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = total_ ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(frac * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
  std::fprintf(stderr, "%s%s [%s] %zu/%zu %.1f/s %s %s%s", tty_ ? "\r" : "", label_.c_str(), bar.c_str(),
               done_, total_, rate, final_line ? ("in " + std::to_string(static_cast<int>(elapsed)) + "s").c_str()
                                               : ("eta " + std::to_string(static_cast<int>(eta)) + "s").c_str(),
               status_.c_str(), final_line ? "\n" : "\033[K");
  std::fflush(stderr);
}

}  // namespace hgi
