#pragma once
// Geometric feature extractors behind one interface: SuperPoint through OpenCV dnn from an
// ONNX file (the HGI paper's geometric features), and SIFT as the model-free fallback.
// Both return keypoints in image coordinates and L2-normalised float descriptors.

#include <functional>
#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/features2d.hpp>

#include "hgi/feature/geometric_features.h"
#include "hgi/feature/superpoint_postprocess.h"
#include "hgi/util/stage_timer.h"

namespace hgi::feature {

/// Which engine runs the network (HGI.SuperPoint.engine). The post-processing is the same.
enum class SuperPointEngine {
  kAuto,       ///< int8 libtorch when it can run here (libtorch, the int8 file, VNNI), else dnn
  kDnn,        ///< OpenCV dnn on the float ONNX file
  kTorch,      ///< libtorch on the float TorchScript file
  kTorchInt8,  ///< libtorch, oneDNN engine, on the int8 TorchScript file
};
std::string ToString(SuperPointEngine engine);
/// Parses auto, dnn, torch, torch-int8; throws InputError naming `origin` otherwise.
SuperPointEngine ParseSuperPointEngine(const std::string& origin, const std::string& name);

struct SuperPointSettings {
  /// HGI.SuperPoint.width: working width in px, a multiple of 8 (0 = the image's own width
  /// rounded down to a multiple of 8); the height keeps the aspect ratio. Chosen from the
  /// time/match trade-off measured in docs/FEATURES.md.
  int width = 512;
  SuperPointEngine engine = SuperPointEngine::kAuto;  ///< HGI.SuperPoint.engine
  /// HGI.SuperPoint.threads: libtorch intra-op threads (process-wide in libtorch). Issue 10:
  /// the HGI thread shares 2 cores with tracking and mapping, so one core for the network.
  int threads = 1;
  /// HGI.SuperPoint.torchModel: a TorchScript file for the torch engines, then required
  /// (else superpoint_v1_int8.pt / superpoint_v1_float.pt in $HGI_TORCH_MODELS or the
  /// models folder).
  std::string torch_model;
  SuperPointPostprocessSettings postprocess;
};

/// One extractor per thread: the OpenCV dnn backend keeps per-call state in its network.
class GeometricExtractor {
 public:
  virtual ~GeometricExtractor() = default;
  /// Backend name as reported in summaries ("superpoint-dnn", "sift").
  virtual std::string name() const = 0;
  virtual int descriptorSize() const = 0;
  /// Keypoints and descriptors of an 8-bit gray image. Adds stage times to `times`.
  virtual GeometricFeatures extract(const cv::Mat& gray, StageTimes* times = nullptr) = 0;
};

/// The size SuperPoint runs at for an image (width and height multiples of 8).
cv::Size SuperPointWorkingSize(cv::Size image, int width);

/// Raw network outputs for a gray image already at a valid working size.
using SuperPointInference = std::function<SuperPointTensors(const cv::Mat& gray_working)>;

/// The extraction every SuperPoint backend shares: resize to the working size, `infer`,
/// post-process, map keypoints back to image pixels. Stages "superpoint_inference" (resize
/// included) and "superpoint_postprocess".
GeometricFeatures ExtractSuperPoint(const cv::Mat& gray, const SuperPointSettings& settings,
                                    const SuperPointInference& infer, StageTimes* times);

class SuperPointDnnExtractor final : public GeometricExtractor {
 public:
  /// Loads the ONNX file and checks its outputs on a small input. Throws InputError naming
  /// the file when it is missing, unreadable or not a SuperPoint network.
  SuperPointDnnExtractor(const std::string& model_path, const SuperPointSettings& settings);

  std::string name() const override { return "superpoint-dnn"; }
  int descriptorSize() const override { return descriptor_size_; }
  GeometricFeatures extract(const cv::Mat& gray, StageTimes* times = nullptr) override;

  /// Raw network outputs for a gray image already at a valid working size.
  SuperPointTensors infer(const cv::Mat& gray_working);
  const SuperPointSettings& settings() const { return settings_; }

 private:
  std::string path_;
  SuperPointSettings settings_;
  cv::dnn::Net net_;
  int descriptor_size_ = 0;
};

class SiftExtractor final : public GeometricExtractor {
 public:
  /// At most `max_keypoints` SIFT features on the full-resolution image.
  explicit SiftExtractor(int max_keypoints);

  std::string name() const override { return "sift"; }
  int descriptorSize() const override { return kSiftDescriptorSize; }
  GeometricFeatures extract(const cv::Mat& gray, StageTimes* times = nullptr) override;

 private:
  static constexpr int kSiftDescriptorSize = 128;
  cv::Ptr<cv::SIFT> sift_;
};

}  // namespace hgi::feature
