#pragma once
// Loading ONNX models through OpenCV dnn with one-line errors naming the file.

#include <string>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/dnn.hpp>

namespace hgi::feature {

/// Reads an ONNX file; throws InputError naming it when it is missing, not a file, unreadable
/// or not a model OpenCV can import.
cv::dnn::Net LoadOnnxModel(const std::string& path);

/// Silences OpenCV's own log while a model is probed, so that a wrong model gives our one-line
/// error instead of pages of layer diagnostics; restores the level afterwards.
class QuietOpenCvLog {
 public:
  QuietOpenCvLog()
      : previous_(cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT)) {}
  ~QuietOpenCvLog() { cv::utils::logging::setLogLevel(previous_); }
  QuietOpenCvLog(const QuietOpenCvLog&) = delete;
  QuietOpenCvLog& operator=(const QuietOpenCvLog&) = delete;

 private:
  cv::utils::logging::LogLevel previous_;
};

}  // namespace hgi::feature
