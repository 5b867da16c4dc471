#pragma once
// HGI features per frame: the geometric set of a triple's centre (SuperPoint or SIFT on each
// of the three frames, diversity filter, triple merge) and the salient set of the same HGI
// frame (saliency heatmap, salient keypoints, salient descriptors). Every third frame is an
// HGI frame: frames 3k, 3k+1, 3k+2 form a triple whose centre 3k+1 is the HGI frame.

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hgi/feature/diversity_filter.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/feature/saliency_model.h"
#include "hgi/feature/salient_descriptor.h"
#include "hgi/feature/salient_keypoints.h"
#include "hgi/feature/superpoint.h"
#include "hgi/feature/triple_merge.h"
#include "hgi/io/settings.h"
#include "hgi/util/stage_timer.h"

namespace hgi::feature {

/// Frames per triple (the paper merges t-1, t, t+1), hence one HGI frame in three.
inline constexpr std::size_t kTripleFrames = 3;
inline bool IsHgiFrame(std::size_t index) { return index % kTripleFrames == 1; }

enum class GeometricBackend { kAuto, kSuperPoint, kSift };
enum class SaliencyBackend { kAuto, kOnnx, kSpectralResidual };
std::string ToString(GeometricBackend backend);
std::string ToString(SaliencyBackend backend);

struct HgiFeatureSettings {
  /// HGI.SuperPoint.backend: auto (SuperPoint when a model is found, else SIFT), superpoint
  /// (a model is required) or sift.
  GeometricBackend geometric_backend = GeometricBackend::kAuto;
  std::string superpoint_model;  ///< HGI.SuperPoint.model: a file, then required
  SuperPointSettings superpoint;
  DiversitySettings diversity;
  /// HGI.Saliency.backend: auto (ONNX when a model is found, else spectral residual), onnx
  /// (a model is required) or spectral.
  SaliencyBackend saliency_backend = SaliencyBackend::kAuto;
  std::string saliency_model;  ///< HGI.Saliency.model: a file, then required
  OnnxSaliencySettings onnx_saliency;
  /// Used when the model was found by its usual name (not named by --saliency or
  /// HGI.Saliency.model) and the input settings are the original's (640x480 letterbox).
  ResizedSaliencySettings resized_saliency;
  SpectralResidualSettings spectral_residual;
  SalientKeypointSettings salient_keypoints;
  SalientDescriptorSettings salient_descriptor;
  std::string models_dir;  ///< HGI.modelsDir: folder searched for the usual model file names

  /// Reads the HGI.* keys (defaults for absent ones); throws InputError on invalid values.
  static HgiFeatureSettings FromSettings(const io::Settings& settings);
  /// Throws InputError naming `origin` when a value is out of range.
  void validate(const std::string& origin) const;
};

/// Model choices from the command line; they take precedence over the settings file.
struct ModelOptions {
  std::string models_dir;        ///< --models DIR
  std::string superpoint_model;  ///< --superpoint FILE
  std::string saliency_model;    ///< --saliency FILE
};

/// A backend and a line saying which one it is and where its model came from.
template <typename Backend>
struct ChosenBackend {
  std::unique_ptr<Backend> backend;
  std::string description;
};

/// SuperPoint when asked for or found, else SIFT with a warning (see model_discovery.h).
ChosenBackend<GeometricExtractor> CreateGeometricExtractor(const HgiFeatureSettings& settings,
                                                           const ModelOptions& models);
/// The ONNX heatmap model when asked for or found, else spectral residual with a warning. A
/// model found by its usual name runs as an AspectSaliencyModel (a resized copy for the
/// image's aspect when one is found) when UsesResizedSaliency says so.
ChosenBackend<SaliencyModel> CreateSaliencyModel(const HgiFeatureSettings& settings,
                                                 const ModelOptions& models);
/// Whether the saliency model found at `where` runs as resized copies: HGI.Saliency.width > 0,
/// the model not named directly, and the input settings those of the original (640x480,
/// letterbox), which the copies are derived from.
bool UsesResizedSaliency(const HgiFeatureSettings& settings, const ModelLocation& where);
/// Where resized copies are looked for, in order: $HGI_TORCH_MODELS (the derived models), the
/// build's models folder (../models from the executable), the folder of the original.
std::vector<std::string> ResizedSaliencyDirs(const ModelLocation& where);

/// Geometric features of one frame, before and after the diversity filter.
struct FrameGeometric {
  std::size_t frame = 0;
  GeometricFeatures raw;
  GeometricFeatures filtered;
  StageTimes times;
};

/// Salient features of one HGI frame.
struct SalientFeatures {
  cv::Mat saliency;                     ///< CV_32F heatmap in [0,1]
  SalientKeypoints detection;           ///< every keypoint drawn
  std::vector<cv::KeyPoint> keypoints;  ///< those with a descriptor, one per row below
  cv::Mat descriptors;                  ///< CV_8U, 128 bytes per row
  StageTimes times;
};

struct HgiFrame {
  std::size_t frame = 0;                             ///< the centre frame's index
  std::array<FrameGeometric, kTripleFrames> triple;  ///< previous, centre, next
  MergedFeatures geometric;                          ///< the merged geometric set
  SalientFeatures salient;
  StageTimes times;  ///< every stage of the triple and of the salient set
};

class HgiFeatureExtractor {
 public:
  HgiFeatureExtractor(HgiFeatureSettings settings, std::unique_ptr<GeometricExtractor> geometric,
                      std::unique_ptr<SaliencyModel> saliency);

  /// Feeds frame `index`; returns the HGI frame when the frame completes a triple. Frames must
  /// come in order; a gap drops the unfinished triple.
  std::optional<HgiFrame> addFrame(std::size_t index, const cv::Mat& gray);

  /// The stages on their own.
  FrameGeometric geometric(std::size_t index, const cv::Mat& gray);
  SalientFeatures salient(const cv::Mat& gray);
  HgiFrame merge(std::array<FrameGeometric, kTripleFrames> triple, SalientFeatures salient) const;

  const HgiFeatureSettings& settings() const { return settings_; }
  const GeometricExtractor& geometricExtractor() const { return *geometric_; }
  const SaliencyModel& saliencyModel() const { return *saliency_; }

 private:
  HgiFeatureSettings settings_;
  std::unique_ptr<GeometricExtractor> geometric_;
  std::unique_ptr<SaliencyModel> saliency_;
  std::vector<FrameGeometric> pending_;  ///< the unfinished triple's frames
  std::optional<SalientFeatures> pending_salient_;
};

}  // namespace hgi::feature
