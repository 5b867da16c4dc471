#pragma once
// Inputs for the benchmarks: real frames from $HGI_DATA and models from $HGI_MODELS when set,
// resized to the benchmark's image size; a textured synthetic image otherwise.

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace hgi::bench {

/// KITTI odometry (sequences 00-02) and EuRoC cam0 image sizes.
inline const cv::Size kKittiSize(1241, 376);
inline const cv::Size kEurocSize(752, 480);

inline std::optional<std::string> FromEnv(const char* variable, const std::string& relative) {
  const char* root = std::getenv(variable);
  if (!root || !*root) return std::nullopt;
  const auto path = std::filesystem::path(root) / relative;
  if (!std::filesystem::exists(path)) return std::nullopt;
  return path.string();
}

inline std::optional<std::string> SharedModel(const std::string& file) {
  return FromEnv("HGI_MODELS", file);
}

/// A real gray frame of the dataset resized to `size`, or smoothed noise of that size.
inline cv::Mat BenchImage(const std::string& data_relative, cv::Size size) {
  cv::Mat gray;
  if (const auto path = FromEnv("HGI_DATA", data_relative))
    gray = cv::imread(*path, cv::IMREAD_GRAYSCALE);
  if (gray.empty()) {
    gray.create(size, CV_8U);
    cv::RNG(1).fill(gray, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(gray, gray, cv::Size(7, 7), 0);
    return gray;
  }
  if (gray.size() != size) cv::resize(gray, gray, size, 0, 0, cv::INTER_LINEAR);
  return gray;
}

inline cv::Mat EurocImage(int index) {
  // The first frames of V1_01 cam0, listed in data.csv order.
  static const char* kFrames[] = {"1403715273262142976", "1403715273312143104",
                                  "1403715273362142976"};
  return BenchImage(std::string("euroc_v101_micro/mav0/cam0/data/") + kFrames[index] + ".png",
                    kEurocSize);
}

}  // namespace hgi::bench
