#include "hgi/feature/superpoint.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "hgi/feature/onnx_model.h"
#include "hgi/util/error.h"

namespace hgi::feature {

namespace {

const std::vector<cv::String> kOutputNames = {"semi", "desc"};

int RoundToCell(double v) {
  return std::max(kSuperPointCell,
                  static_cast<int>(std::lround(v / kSuperPointCell)) * kSuperPointCell);
}

}  // namespace

std::string ToString(SuperPointEngine engine) {
  switch (engine) {
    case SuperPointEngine::kAuto:
      return "auto";
    case SuperPointEngine::kDnn:
      return "dnn";
    case SuperPointEngine::kTorch:
      return "torch";
    case SuperPointEngine::kTorchInt8:
      return "torch-int8";
  }
  return "unknown";
}

SuperPointEngine ParseSuperPointEngine(const std::string& origin, const std::string& name) {
  for (SuperPointEngine e : {SuperPointEngine::kAuto, SuperPointEngine::kDnn,
                             SuperPointEngine::kTorch, SuperPointEngine::kTorchInt8})
    if (name == ToString(e)) return e;
  throw InputError(origin, "HGI.SuperPoint.engine must be auto, dnn, torch or torch-int8, not '" +
                               name + "'");
}

cv::Size SuperPointWorkingSize(cv::Size image, int width) {
  // A width that is not a multiple of 8 is rounded down (settings reject it; callers may not).
  const int requested = width > 0 ? width : image.width;
  const int w = std::max(kSuperPointCell, requested / kSuperPointCell * kSuperPointCell);
  const int h = RoundToCell(static_cast<double>(w) * image.height / image.width);
  return {w, h};
}

SuperPointDnnExtractor::SuperPointDnnExtractor(const std::string& model_path,
                                               const SuperPointSettings& settings)
    : path_(model_path), settings_(settings) {
  net_ = LoadOnnxModel(path_);
  SuperPointTensors probe;
  try {
    QuietOpenCvLog quiet;
    probe = infer(cv::Mat::zeros(kSuperPointProbeSide, kSuperPointProbeSide, CV_8U));
  } catch (const cv::Exception& e) {
    throw InputError(path_,
                     "not a SuperPoint model (needs input [1,1,H,W] and outputs semi, desc): " +
                         std::string(e.err));
  }
  descriptor_size_ = SuperPointProbeDescriptorSize(probe, path_);
}

SuperPointTensors SuperPointDnnExtractor::infer(const cv::Mat& gray_working) {
  CV_Assert(gray_working.type() == CV_8U && gray_working.cols % kSuperPointCell == 0 &&
            gray_working.rows % kSuperPointCell == 0);
  net_.setInput(cv::dnn::blobFromImage(gray_working, 1.0 / 255.0));
  std::vector<cv::Mat> outputs;
  net_.forward(outputs, kOutputNames);
  // The network reuses its output buffers on the next forward.
  return {outputs.at(0).clone(), outputs.at(1).clone()};
}

GeometricFeatures ExtractSuperPoint(const cv::Mat& gray, const SuperPointSettings& settings,
                                    const SuperPointInference& infer, StageTimes* times) {
  CV_Assert(gray.type() == CV_8U);
  const cv::Size working = SuperPointWorkingSize(gray.size(), settings.width);
  SuperPointTensors tensors;
  {
    ScopedStage stage(times, "superpoint_inference");
    cv::Mat resized;
    if (working == gray.size())
      resized = gray;
    else
      cv::resize(gray, resized, working, 0, 0, cv::INTER_AREA);
    tensors = infer(resized);
  }
  ScopedStage stage(times, "superpoint_postprocess");
  GeometricFeatures features = PostprocessSuperPoint(tensors, settings.postprocess);
  // Pixel centres map onto pixel centres, as cv::resize samples them.
  const float sx = static_cast<float>(gray.cols) / working.width;
  const float sy = static_cast<float>(gray.rows) / working.height;
  for (cv::KeyPoint& kp : features.keypoints) {
    kp.pt = {(kp.pt.x + 0.5f) * sx - 0.5f, (kp.pt.y + 0.5f) * sy - 0.5f};
    kp.size *= sx;
  }
  return features;
}

GeometricFeatures SuperPointDnnExtractor::extract(const cv::Mat& gray, StageTimes* times) {
  return ExtractSuperPoint(
      gray, settings_, [this](const cv::Mat& working) { return infer(working); }, times);
}

SiftExtractor::SiftExtractor(int max_keypoints)
    : sift_(cv::SIFT::create(std::max(0, max_keypoints))) {}

GeometricFeatures SiftExtractor::extract(const cv::Mat& gray, StageTimes* times) {
  ScopedStage stage(times, "sift");
  GeometricFeatures f;
  sift_->detectAndCompute(gray, cv::noArray(), f.keypoints, f.descriptors);
  if (f.descriptors.empty()) f.descriptors.create(0, kSiftDescriptorSize, CV_32F);
  NormalizeRowsL2(f.descriptors);
  return f;
}

}  // namespace hgi::feature
