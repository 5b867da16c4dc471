#pragma once
// Descriptors for vocabulary training, from the project's own extractors (src/hgi/feature/),
// so a vocabulary is trained on what the system will transform:
//   orb:        feature::OrbExtractor, ORB-SLAM2's extractor (its descriptors fit ORBvoc.txt);
//   superpoint: SuperPoint through OpenCV dnn; the model is required (--models, --superpoint
//               or $HGI_MODELS); without it, train a sift vocabulary, which is what the
//               geometric features fall back to;
//   sift:       SIFT, the geometric features' model-free fallback (128 floats);
//   salient:    the saliency heatmap (the ONNX model when found, else spectral residual), the
//               salient keypoints and the salient descriptor of the HGI paper.
// One extractor per training run: models load once.

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "hgi/bow/descriptor_traits.h"
#include "hgi/feature/hgi_features.h"
#include "hgi/feature/orb_extractor.h"

namespace hgi::bow {

/// Features per image when none are asked for: ORB-SLAM2's KITTI ORBextractor.nFeatures for
/// ORB, the HGI paper's 1000 for the others.
int DefaultFeaturesPerImage(DescriptorType type);

class TrainingExtractor {
 public:
  /// `hgi` holds the HGI feature settings (backends, SuperPoint width, salient keypoints);
  /// the keypoint counts are set from max_features. Throws InputError when a required model
  /// is missing or does not load.
  TrainingExtractor(DescriptorType type, int max_features, const feature::ModelOptions& models = {},
                    feature::HgiFeatureSettings hgi = {});

  /// At most max_features descriptors of an 8-bit gray image, one row each.
  cv::Mat extract(const cv::Mat& gray);
  /// What extracts, with the backend and model it uses.
  const std::string& name() const { return name_; }

 private:
  feature::HgiFeatureSettings hgi_;
  std::unique_ptr<feature::OrbExtractor> orb_;
  std::unique_ptr<feature::GeometricExtractor> geometric_;
  std::unique_ptr<feature::SaliencyModel> saliency_;
  std::string name_;
};

}  // namespace hgi::bow
