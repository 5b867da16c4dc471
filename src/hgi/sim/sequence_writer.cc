#include "hgi/sim/sequence_writer.h"

#include "hgi/io/kitti_calib.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "hgi/util/error.h"
#include "hgi/util/progress.h"

namespace hgi::sim {

namespace {
void WriteTimes(const std::string& path, const io::Trajectory& trajectory, std::size_t frames) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot open for writing");
  char buf[32];
  for (std::size_t i = 0; i < frames; ++i) {
    std::snprintf(buf, sizeof(buf), "%.6e\n", trajectory.poses[i].timestamp);
    out << buf;
  }
  out.flush();
  if (!out) throw InputError(path, "write failed");
}
}  // namespace

SequenceWriteResult WriteKittiSequence(const Simulator& sim, const SequenceWriteOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SequenceWriteResult result;
  result.paths = MakeKittiPaths(options.root, options.sequence);
  const KittiPaths& paths = result.paths;
  std::error_code ec;
  std::filesystem::create_directories(paths.image_dir, ec);
  if (ec) throw InputError(paths.image_dir, "cannot create folder: " + ec.message());
  std::filesystem::create_directories(std::filesystem::path(paths.poses).parent_path(), ec);
  if (ec) throw InputError(paths.poses, "cannot create folder: " + ec.message());

  const std::size_t frames =
      options.frames > 0 ? std::min(options.frames, sim.frameCount()) : sim.frameCount();
  result.frames = frames;
  io::Trajectory written = sim.groundTruth();
  written.poses.resize(frames);
  io::WriteKittiPoses(paths.poses, written);
  WriteTimes(paths.times, written, frames);
  io::WriteKittiCalibration(paths.calib, sim.camera(), sim.settings().stereo_baseline);

  std::vector<std::size_t> todo = options.only;
  if (todo.empty())
    for (std::size_t i = 0; i < frames; ++i) todo.push_back(i);
  for (std::size_t i : todo)
    if (i >= frames)
      throw InputError("", "sim: frame " + std::to_string(i) + " is beyond the sequence's " +
                               std::to_string(frames) + " frames");
  const std::vector<int> png{cv::IMWRITE_PNG_COMPRESSION, options.png_compression};
  std::atomic<std::size_t> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&](ProgressBar* bar) {
    try {
      const auto context = sim.makeContext();
      for (std::size_t k = next++; k < todo.size(); k = next++) {
        const std::size_t i = todo[k];
        const cv::Mat image = sim.render(i, context.get());
        const std::string file =
            (std::filesystem::path(paths.image_dir) / KittiImageName(i)).string();
        if (!cv::imwrite(file, image, png)) throw InputError(file, "cannot write image");
        const std::size_t finished = ++done;
        if (bar) bar->update(finished);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = todo.size();  // the others stop at their next frame
    }
  };
  {
    std::unique_ptr<ProgressBar> bar;
    if (options.progress) bar = std::make_unique<ProgressBar>("render", todo.size());
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(1, options.threads); ++t) pool.emplace_back(work, nullptr);
    work(bar.get());
    for (auto& t : pool) t.join();
    if (bar && !failure) {
      bar->update(done);
      bar->finish();
    }
  }
  if (failure) std::rethrow_exception(failure);
  result.images = todo.size();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hgi::sim
