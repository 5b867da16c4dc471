#pragma once
// A larger geometric set for verification only (VerificationSettings::geometric_width): the
// centre frame's own SuperPoint keypoints at a working width of their own, unfiltered. The
// merged set of the triple (diversity filter, triple merge) is what the paper's geometric
// words come from and stays so; at width 320 on half-resolution KITTI it has about 105
// points, which give a true revisit seen 20-50 degrees away too few ratio-test matches for a
// RANSAC (docs/LOOPS.md, sixth round). Verification has no reason to keep the detector's
// small set, only its cost.

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/feature/superpoint.h"
#include "hgi/loop/geometric_verification.h"
#include "hgi/loop/loop_words.h"
#include "hgi/util/stage_timer.h"

namespace hgi::loop {

/// Points and CV_32F descriptors of a geometric set, as verification keeps them.
VerificationFeatures ToVerificationFeatures(const feature::GeometricFeatures& features);

/// Extracts the verification set of an HGI frame from its centre frame. One per thread (the
/// extractor keeps per-call state).
class VerificationSetExtractor {
 public:
  /// `extractor`: a geometric extractor at the verification width (not null).
  explicit VerificationSetExtractor(std::unique_ptr<feature::GeometricExtractor> extractor);
  /// Stage "verification_set".
  VerificationFeatures extract(const cv::Mat& centre_gray, StageTimes* times = nullptr);
  std::string name() const { return extractor_->name(); }

 private:
  std::unique_ptr<feature::GeometricExtractor> extractor_;
};

/// Replaces each record's verification geometric set (LoopWords::features) by the one of the
/// record of `sets` for the same frame, and adds the stage times that made it. Throws
/// std::invalid_argument when the frames differ (another sequence or frame count).
void UseVerificationSets(std::vector<LoopWordsRecord>* records,
                         const std::vector<LoopWordsRecord>& sets);

}  // namespace hgi::loop
