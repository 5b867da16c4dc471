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
#include <vector>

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
  /// HGI.Saliency.threads: OpenCV's thread count (cv::setNumThreads, process-wide: OpenCV has
  /// no per-network count) set when the model loads; 0 leaves OpenCV's default (all cores).
  int threads = 0;
};

/// Resized copies of the attention-centre model (tools/resize_saliency_onnx.py): the same
/// network on a canvas fitted to the image's aspect ratio, so that less of its compute runs on
/// letterbox padding. Input sides are multiples of the backbone's stride, 32.
inline constexpr int kSaliencyInputMultiple = 32;
inline constexpr const char* kResizedSaliencyFilePrefix = "attention_center_saliency_";

struct ResizedSaliencySettings {
  /// HGI.Saliency.width, px: input width of the resized model for the image's aspect ratio (a
  /// multiple of 32); 0 = always the original 640x480 letterbox. 320 (ours): the cheapest size
  /// measured, with the same loop P/R as 640x480 on the training renders (docs/BENCHMARKS.md,
  /// issue 10).
  int width = 320;
};

/// Input size of the resized model for images of `image` size at input width `width`: the
/// letterboxed image height rounded to the nearest multiple of 32, at least 32 (the letterbox
/// then shrinks the image by at most 16 px of height to fit, or pads it by at most 16).
cv::Size ResizedSaliencyInput(cv::Size image, int width);
/// File name of the resized model: attention_center_saliency_<W>x<H>.onnx.
std::string ResizedSaliencyFileName(cv::Size input);
/// The first folder of `dirs` that holds the resized model for `input`; "" when none does.
std::string FindResizedSaliencyModel(const std::vector<std::string>& dirs, cv::Size input);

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
  /// Makes the choices that depend on the image size for images of `image` size now rather
  /// than at the first compute(), so that name() says what will run. Default: nothing.
  virtual void prepare(cv::Size /*image*/) {}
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

/// The attention-centre model at the input size that fits the image: for each new image size
/// it looks for the resized copy (ResizedSaliencyFileName) in `dirs` and runs it, or runs the
/// original 640x480 letterbox model, with one log line, when no copy is there or it does not
/// load.
class AspectSaliencyModel final : public SaliencyModel {
 public:
  AspectSaliencyModel(std::unique_ptr<OnnxSaliencyModel> original, std::vector<std::string> dirs,
                      const ResizedSaliencySettings& settings, int threads);
  /// The model running for the last image size ("onnx:<file>"; the original's before any).
  std::string name() const override;
  cv::Mat compute(const cv::Mat& image) override;
  void prepare(cv::Size image) override;
  /// The resized model's file for the last image size; "" when the original runs.
  const std::string& resizedPath() const { return resized_path_; }

 private:
  std::unique_ptr<OnnxSaliencyModel> original_;
  std::vector<std::string> dirs_;
  ResizedSaliencySettings settings_;
  int threads_ = 0;
  cv::Size image_size_;
  std::unique_ptr<OnnxSaliencyModel> resized_;
  std::string resized_path_;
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
