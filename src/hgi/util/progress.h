#pragma once
// A one-line progress bar for long loops (rendering, training, SLAM runs), written to stderr.
// Redraws at most every `min_interval` seconds and only when stderr is a terminal, so logs
// and CI output stay short; a final line is always printed by finish().

#include <chrono>
#include <cstddef>
#include <string>

namespace hgi {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total, double min_interval = 0.5);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Sets the number of finished items and an optional status text (e.g. "fps 21.3 OK").
  void update(std::size_t done, const std::string& status = "");
  void finish(const std::string& status = "");

 private:
  void draw(bool final_line);

  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  std::string status_;
  double min_interval_;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace hgi
