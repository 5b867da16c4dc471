#pragma once
// Saliency models: a heatmap S in [0,1] at image size, where people would look. Backends: an
// ONNX heatmap network through OpenCV dnn (the learned attention-centre model of the shared
// models folder, or a SALGAN exported with tools/export_salgan_onnx.py) and OpenCV's
// spectral-residual saliency (Hou & Zhang, CVPR 2007) as the model-free fallback.
//
// ONNX contract: one input [1,3,H,W], RGB in [0,1] without mean or std (any other
// normalisation must be inside the graph); one output [1,1,h,w] (or [1,h,w]) of saliency,
// higher = more salient, any range (it is min-max normalised here). H and W are settings;
// when h,w differ from H,W the map is resized to H,W before the letterbox crop.

#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

namespace hgi::feature {

/// How an image is fitted to the network's fixed input size.
enum class SaliencyResize {
  kLetterbox,  ///< keep the aspect ratio, centre, pad with 0 (tf.image.resize_with_pad)
  kStretch,    ///< resize to the input size, ignoring the aspect ratio (SALGAN's training)
};
SaliencyResize ParseSaliencyResize(const std::string& name);  // "letterbox" or "stretch"
std::string ToString(SaliencyResize resize);

struct OnnxSaliencySettings {
  int input_width = 640;   ///< HGI.Saliency.inputWidth (attention-centre model: 640)
  int input_height = 480;  ///< HGI.Saliency.inputHeight (attention-centre model: 480)
  SaliencyResize resize = SaliencyResize::kLetterbox;  ///< HGI.Saliency.resize (model README)
};

struct SpectralResidualSettings {
  /// HGI.Saliency.spectralSize, px: side of the square image the spectrum is computed on
  /// (Hou & Zhang and OpenCV: 64).
  int size = 64;
};

/// One model per thread, like the geometric extractors.
class SaliencyModel {
 public:
  virtual ~SaliencyModel() = default;
  /// Backend name as reported in summaries ("onnx:<file>", "spectral-residual").
  virtual std::string name() const = 0;
  /// Heatmap of an 8-bit gray or BGR image: CV_32F at the image's size, min 0 and max 1
  /// (all 0 for a map without contrast).
  virtual cv::Mat compute(const cv::Mat& image) = 0;
};

class OnnxSaliencyModel final : public SaliencyModel {
 public:
  /// Loads the file and runs it once on a blank input to check the shapes; throws InputError
  /// naming the file when it is missing, unreadable or not a one-channel heatmap model.
  OnnxSaliencyModel(const std::string& model_path, const OnnxSaliencySettings& settings);
  std::string name() const override;
  cv::Mat compute(const cv::Mat& image) override;

 private:
  cv::Mat forward(const cv::Mat& rgb_input);
  std::string path_;
  OnnxSaliencySettings settings_;
  cv::dnn::Net net_;
};

class SpectralResidualSaliency final : public SaliencyModel {
 public:
  explicit SpectralResidualSaliency(const SpectralResidualSettings& settings = {});
  std::string name() const override { return "spectral-residual"; }
  cv::Mat compute(const cv::Mat& image) override;

 private:
  SpectralResidualSettings settings_;
};

/// Rescales a CV_32F map to min 0, max 1 (all 0 when it is constant).
cv::Mat NormalizeMinMax(const cv::Mat& map);

/// Where the image lands inside a letterboxed network input of `input` size.
cv::Rect LetterboxRect(cv::Size image, cv::Size input);

}  // namespace hgi::feature
