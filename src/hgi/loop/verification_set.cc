#include "hgi/loop/verification_set.h"

#include <stdexcept>

namespace hgi::loop {

VerificationFeatures ToVerificationFeatures(const feature::GeometricFeatures& features) {
  VerificationFeatures v;
  v.points.reserve(features.keypoints.size());
  for (const auto& k : features.keypoints) v.points.push_back(k.pt);
  features.descriptors.convertTo(v.descriptors, CV_32F);
  return v;
}

VerificationSetExtractor::VerificationSetExtractor(
    std::unique_ptr<feature::GeometricExtractor> extractor)
    : extractor_(std::move(extractor)) {
  if (!extractor_) throw std::invalid_argument("VerificationSetExtractor: no extractor");
}

VerificationFeatures VerificationSetExtractor::extract(const cv::Mat& centre_gray,
                                                       StageTimes* times) {
  StageTimes own;
  VerificationFeatures v;
  {
    ScopedStage stage(&own, "verification_set");
    v = ToVerificationFeatures(extractor_->extract(centre_gray));
  }
  if (times != nullptr) times->merge(own);
  return v;
}

void UseVerificationSets(std::vector<LoopWordsRecord>* records,
                         const std::vector<LoopWordsRecord>& sets) {
  if (records->size() != sets.size())
    throw std::invalid_argument("UseVerificationSets: another number of HGI frames");
  for (std::size_t i = 0; i < sets.size(); ++i) {
    LoopWordsRecord& r = (*records)[i];
    if (r.words.frame != sets[i].words.frame)
      throw std::invalid_argument("UseVerificationSets: another frame");
    r.words.features = sets[i].words.features;
    r.times.merge(sets[i].times);
  }
}

}  // namespace hgi::loop
