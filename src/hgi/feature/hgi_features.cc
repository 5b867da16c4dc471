#include "hgi/feature/hgi_features.h"

#include <utility>

namespace hgi::feature {

HgiFeatureExtractor::HgiFeatureExtractor(HgiFeatureSettings settings,
                                         std::unique_ptr<GeometricExtractor> geometric,
                                         std::unique_ptr<SaliencyModel> saliency)
    : settings_(std::move(settings)),
      geometric_(std::move(geometric)),
      saliency_(std::move(saliency)) {
  CV_Assert(geometric_ && saliency_);
}

FrameGeometric HgiFeatureExtractor::geometric(std::size_t index, const cv::Mat& gray) {
  FrameGeometric g;
  g.frame = index;
  g.raw = geometric_->extract(gray, &g.times);
  {
    ScopedStage stage(&g.times, "diversity_filter");
    g.filtered = DiversityFilter(g.raw, settings_.diversity);
  }
  return g;
}

SalientFeatures HgiFeatureExtractor::salient(const cv::Mat& gray) {
  SalientFeatures s;
  {
    ScopedStage stage(&s.times, "saliency_model");
    s.saliency = saliency_->compute(gray);
  }
  {
    ScopedStage stage(&s.times, "salient_keypoints");
    s.detection = DetectSalientKeypoints(gray, s.saliency, settings_.salient_keypoints);
  }
  {
    ScopedStage stage(&s.times, "salient_descriptors");
    std::vector<int> kept;
    s.descriptors =
        ComputeSalientDescriptors(gray, s.detection.keypoints, settings_.salient_descriptor, &kept);
    for (int i : kept) s.keypoints.push_back(s.detection.keypoints[static_cast<std::size_t>(i)]);
  }
  return s;
}

HgiFrame HgiFeatureExtractor::merge(std::array<FrameGeometric, kTripleFrames> triple,
                                    SalientFeatures salient) const {
  HgiFrame h;
  h.frame = triple[1].frame;
  for (const FrameGeometric& g : triple) h.times.merge(g.times);
  {
    ScopedStage stage(&h.times, "triple_merge");
    h.geometric = TripleMerge(triple[0].filtered, triple[1].filtered, triple[2].filtered,
                              triple[1].raw.size());
  }
  h.times.merge(salient.times);
  h.triple = std::move(triple);
  h.salient = std::move(salient);
  return h;
}

std::optional<HgiFrame> HgiFeatureExtractor::addFrame(std::size_t index, const cv::Mat& gray) {
  const std::size_t position = index % kTripleFrames;
  const bool continues = !pending_.empty() && pending_.back().frame + 1 == index;
  if (position == 0 || !continues) {
    pending_.clear();
    pending_salient_.reset();
    if (position != 0) return std::nullopt;  // joined mid-triple: wait for the next one
  }
  pending_.push_back(geometric(index, gray));
  if (IsHgiFrame(index)) pending_salient_ = salient(gray);
  if (pending_.size() < kTripleFrames) return std::nullopt;

  std::array<FrameGeometric, kTripleFrames> triple = {
      std::move(pending_[0]), std::move(pending_[1]), std::move(pending_[2])};
  SalientFeatures s = std::move(*pending_salient_);
  pending_.clear();
  pending_salient_.reset();
  return merge(std::move(triple), std::move(s));
}

}  // namespace hgi::feature
