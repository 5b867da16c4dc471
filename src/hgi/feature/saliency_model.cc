#include "hgi/feature/saliency_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>
#include <opencv2/saliency.hpp>
#include <spdlog/spdlog.h>

#include "hgi/feature/onnx_model.h"
#include "hgi/util/error.h"

namespace hgi::feature {

namespace {

cv::Mat ToGray(const cv::Mat& image) {
  CV_Assert(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3));
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

// RGB float in [0,1], the ONNX contract's value range.
cv::Mat ToUnitRgb(const cv::Mat& image) {
  CV_Assert(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3));
  cv::Mat rgb;
  cv::cvtColor(image, rgb, image.channels() == 1 ? cv::COLOR_GRAY2RGB : cv::COLOR_BGR2RGB);
  rgb.convertTo(rgb, CV_32F, 1.0 / 255.0);
  return rgb;
}

}  // namespace

SaliencyResize ParseSaliencyResize(const std::string& name) {
  if (name == "letterbox") return SaliencyResize::kLetterbox;
  if (name == "stretch") return SaliencyResize::kStretch;
  throw InputError("", "unknown saliency resize '" + name + "' (expected letterbox or stretch)");
}

std::string ToString(SaliencyResize resize) {
  return resize == SaliencyResize::kLetterbox ? "letterbox" : "stretch";
}

cv::Mat NormalizeMinMax(const cv::Mat& map) {
  CV_Assert(map.type() == CV_32F);
  double lo = 0, hi = 0;
  cv::minMaxLoc(map, &lo, &hi);
  if (!(hi > lo)) return cv::Mat::zeros(map.size(), CV_32F);
  cv::Mat out;
  cv::subtract(map, cv::Scalar(lo), out);  // the minimum becomes exactly 0
  out *= 1.0 / (hi - lo);
  // Rounding may leave the maximum a hair off 1; clamp so the range is exactly [0, 1].
  cv::threshold(out, out, 1.0, 1.0, cv::THRESH_TRUNC);
  return out;
}

cv::Rect LetterboxRect(cv::Size image, cv::Size input) {
  const double scale =
      std::min(double(input.width) / image.width, double(input.height) / image.height);
  const int w = std::clamp(static_cast<int>(std::lround(image.width * scale)), 1, input.width);
  const int h = std::clamp(static_cast<int>(std::lround(image.height * scale)), 1, input.height);
  return {(input.width - w) / 2, (input.height - h) / 2, w, h};
}

OnnxSaliencyModel::OnnxSaliencyModel(const std::string& model_path,
                                     const OnnxSaliencySettings& settings)
    : path_(model_path), settings_(settings) {
  if (settings_.threads > 0) cv::setNumThreads(settings_.threads);
  net_ = LoadOnnxModel(path_);
  const cv::Size input(settings_.input_width, settings_.input_height);
  try {
    QuietOpenCvLog quiet;
    forward(cv::Mat::zeros(input, CV_32FC3));
  } catch (const cv::Exception& e) {
    throw InputError(
        path_, "not a saliency model for input [1,3," + std::to_string(input.height) + "," +
                   std::to_string(input.width) +
                   "] RGB (set HGI.Saliency.inputWidth/inputHeight for other models): " + e.err);
  } catch (const InputError& e) {
    throw InputError(path_, e.what());
  }
}

std::string OnnxSaliencyModel::name() const {
  return "onnx:" + std::filesystem::path(path_).filename().string();
}

cv::Mat OnnxSaliencyModel::forward(const cv::Mat& rgb_input) {
  net_.setInput(cv::dnn::blobFromImage(rgb_input));
  const cv::Mat out = net_.forward();
  const bool four_d = out.dims == 4 && out.size[0] == 1 && out.size[1] == 1;
  const bool three_d = out.dims == 3 && out.size[0] == 1;
  if (!four_d && !three_d)
    throw InputError("", "output is not a one-channel heatmap [1,1,h,w] (not a saliency model)");
  const int h = out.size[out.dims - 2], w = out.size[out.dims - 1];
  cv::Mat map(h, w, CV_32F, const_cast<float*>(out.ptr<float>()));
  cv::Mat resized;
  if (map.size() == rgb_input.size())
    resized = map.clone();
  else
    cv::resize(map, resized, rgb_input.size(), 0, 0, cv::INTER_LINEAR);
  return resized;
}

cv::Mat OnnxSaliencyModel::compute(const cv::Mat& image) {
  const cv::Size input(settings_.input_width, settings_.input_height);
  const cv::Mat rgb = ToUnitRgb(image);
  // Resized in float: resizing in uint8 moves the model's values by up to 0.15 (models README).
  cv::Mat canvas = cv::Mat::zeros(input, CV_32FC3);
  const cv::Rect placed = settings_.resize == SaliencyResize::kLetterbox
                              ? LetterboxRect(image.size(), input)
                              : cv::Rect({}, input);
  cv::Mat placed_view = canvas(placed);
  cv::resize(rgb, placed_view, placed.size(), 0, 0, cv::INTER_LINEAR);
  const cv::Mat map = forward(canvas)(placed);
  cv::Mat full;
  cv::resize(map, full, image.size(), 0, 0, cv::INTER_LINEAR);
  return NormalizeMinMax(full);
}

cv::Size ResizedSaliencyInput(cv::Size image, int width) {
  CV_Assert(image.width > 0 && image.height > 0 && width > 0);
  const double height = double(width) * image.height / image.width;
  const int multiples = static_cast<int>(std::lround(height / kSaliencyInputMultiple));
  return {width, std::max(multiples, 1) * kSaliencyInputMultiple};
}

std::string ResizedSaliencyFileName(cv::Size input) {
  return std::string(kResizedSaliencyFilePrefix) + std::to_string(input.width) + "x" +
         std::to_string(input.height) + ".onnx";
}

std::string FindResizedSaliencyModel(const std::vector<std::string>& dirs, cv::Size input) {
  const std::string name = ResizedSaliencyFileName(input);
  for (const std::string& dir : dirs) {
    if (dir.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(dir) / name;
    if (std::filesystem::is_regular_file(candidate)) return candidate.string();
  }
  return "";
}

AspectSaliencyModel::AspectSaliencyModel(std::unique_ptr<OnnxSaliencyModel> original,
                                         std::vector<std::string> dirs,
                                         const ResizedSaliencySettings& settings, int threads)
    : original_(std::move(original)), dirs_(std::move(dirs)), settings_(settings),
      threads_(threads) {
  CV_Assert(original_);
}

std::string AspectSaliencyModel::name() const {
  return resized_ ? resized_->name() : original_->name();
}

void AspectSaliencyModel::prepare(cv::Size image) {
  if (image == image_size_) return;
  image_size_ = image;
  resized_.reset();
  resized_path_.clear();
  if (settings_.width <= 0) return;
  const cv::Size input = ResizedSaliencyInput(image, settings_.width);
  std::string dirs_text;
  for (const auto& d : dirs_) dirs_text += (dirs_text.empty() ? "" : ", ") + d;
  const std::string path = FindResizedSaliencyModel(dirs_, input);
  if (path.empty()) {
    spdlog::info("saliency: no {} for {}x{} images in [{}]; using the original 640x480 "
                 "letterbox (tools/make_saliency_models.sh makes it)",
                 ResizedSaliencyFileName(input), image.width, image.height, dirs_text);
    return;
  }
  try {
    OnnxSaliencySettings s;
    s.input_width = input.width;
    s.input_height = input.height;
    s.threads = threads_;
    resized_ = std::make_unique<OnnxSaliencyModel>(path, s);
    resized_path_ = path;
    spdlog::info("saliency: {}x{} images use {} (input {}x{})", image.width, image.height, path,
                 input.width, input.height);
  } catch (const InputError& e) {
    spdlog::warn("saliency: {}; using the original 640x480 letterbox", e.what());
  }
}

cv::Mat AspectSaliencyModel::compute(const cv::Mat& image) {
  prepare(image.size());
  return resized_ ? resized_->compute(image) : original_->compute(image);
}

SpectralResidualSaliency::SpectralResidualSaliency(const SpectralResidualSettings& settings)
    : settings_(settings) {}

cv::Mat SpectralResidualSaliency::compute(const cv::Mat& image) {
  auto model = cv::saliency::StaticSaliencySpectralResidual::create();
  model->setImageWidth(settings_.size);
  model->setImageHeight(settings_.size);
  cv::Mat map;
  if (!model->computeSaliency(ToGray(image), map)) return cv::Mat::zeros(image.size(), CV_32F);
  map.convertTo(map, CV_32F);
  if (map.size() != image.size()) cv::resize(map, map, image.size(), 0, 0, cv::INTER_LINEAR);
  return NormalizeMinMax(map);
}

}  // namespace hgi::feature
