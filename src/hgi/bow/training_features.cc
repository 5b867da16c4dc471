#include "hgi/bow/training_features.h"

#include <stdexcept>

#include "hgi/feature/salient_descriptor.h"
#include "hgi/feature/salient_keypoints.h"
#include "hgi/feature/superpoint.h"
#include "hgi/util/error.h"

namespace hgi::bow {

int DefaultFeaturesPerImage(DescriptorType type) {
  constexpr int kOrbSlam2KittiFeatures = 2000;
  constexpr int kHgiPaperFeatures = 1000;
  return type == DescriptorType::kBinary256 ? kOrbSlam2KittiFeatures : kHgiPaperFeatures;
}

TrainingExtractor::TrainingExtractor(DescriptorType type, int max_features,
                                     const feature::ModelOptions& models,
                                     feature::HgiFeatureSettings hgi)
    : hgi_(std::move(hgi)) {
  if (max_features <= 0) throw std::invalid_argument("features per image must be positive");
  switch (type) {
    case DescriptorType::kBinary256: {
      feature::OrbSettings orb;
      orb.num_features = max_features;
      orb_ = std::make_unique<feature::OrbExtractor>(orb);
      name_ = "ORB extractor (ORB-SLAM2 settings)";
      break;
    }
    case DescriptorType::kFloat256: {
      hgi_.geometric_backend = feature::GeometricBackend::kSuperPoint;  // no SIFT fallback here
      hgi_.superpoint.postprocess.max_keypoints = max_features;
      feature::ChosenBackend<feature::GeometricExtractor> chosen;
      try {
        chosen = feature::CreateGeometricExtractor(hgi_, models);
      } catch (const InputError& e) {
        throw InputError(e.path(), std::string("a superpoint vocabulary needs the SuperPoint ") +
                                       "model (" + e.what() + "); without it the geometric " +
                                       "features use SIFT, whose vocabulary is --type sift");
      }
      geometric_ = std::move(chosen.backend);
      name_ = chosen.description;
      break;
    }
    case DescriptorType::kFloat128:
      geometric_ = std::make_unique<feature::SiftExtractor>(max_features);
      name_ = "sift (the geometric features' fallback)";
      break;
    case DescriptorType::kUint8x128: {
      hgi_.salient_keypoints.max_keypoints = max_features;
      auto chosen = feature::CreateSaliencyModel(hgi_, models);
      saliency_ = std::move(chosen.backend);
      name_ = "salient keypoints and descriptors, saliency " + chosen.description;
      break;
    }
  }
}

cv::Mat TrainingExtractor::extract(const cv::Mat& gray) {
  if (gray.type() != CV_8UC1) throw std::invalid_argument("training images must be 8-bit gray");
  if (orb_) return orb_->extract(gray).descriptors;
  if (geometric_) return geometric_->extract(gray).descriptors;
  const cv::Mat saliency = saliency_->compute(gray);
  const feature::SalientKeypoints detection =
      feature::DetectSalientKeypoints(gray, saliency, hgi_.salient_keypoints);
  return feature::ComputeSalientDescriptors(gray, detection.keypoints, hgi_.salient_descriptor);
}

}  // namespace hgi::bow
