#pragma once
// Geometric verification of loop candidates: the query's features are matched to a stored
// frame's (mutual nearest neighbours that pass the ratio test) and a fundamental matrix is
// fitted with RANSAC; a candidate whose inlier count reaches `min_inliers` is the same place
// seen again. Repeated facades share words but not a consistent epipolar geometry, which is
// what the bag-of-words scores cannot tell apart. The features are either the merged geometric
// set of the triple (SuperPoint, or SIFT without models: float descriptors, L2 distance) or
// the ORB features of the centre frame at the input resolution (binary, Hamming distance),
// several times more keypoints than SuperPoint's at the loop detector's working width.

#include <cstddef>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace hgi::loop {

/// Which features of an HGI frame the verification matches.
enum class VerificationFeatureKind {
  kGeometric,  ///< the merged geometric set of the triple (what the geometric words come from)
  kOrb,        ///< the ORB features of the centre frame, at the input resolution
  /// Both sets, each with its own inlier count: two independent detectors (SuperPoint on the
  /// triple at the working width, ORB on the centre frame at the input resolution) must each
  /// find a consistent epipolar geometry (docs/LOOPS.md, fifth round).
  kBoth,
};
/// geometric, orb, both; throws InputError for anything else.
VerificationFeatureKind ParseVerificationFeatureKind(const std::string& name);
std::string ToString(VerificationFeatureKind kind);
/// Whether a frame's ORB features (LoopWords::orb_features) are needed.
inline bool UsesOrbFeatures(VerificationFeatureKind kind) {
  return kind != VerificationFeatureKind::kGeometric;
}
/// Whether a frame's merged geometric set (LoopWords::features) is needed.
inline bool UsesGeometricFeatures(VerificationFeatureKind kind) {
  return kind != VerificationFeatureKind::kOrb;
}

struct VerificationSettings {
  bool enabled = false;  ///< Loop.verify: off keeps the bag-of-words-only detectors
  /// The features matched (ours: the merged geometric set keeps the first round's behaviour
  /// for code that builds settings by hand; LoopSettings picks the default measured on the
  /// training renders, docs/LOOPS.md).
  VerificationFeatureKind features = VerificationFeatureKind::kGeometric;
  /// Top candidates by score that are verified, best first (ours; chosen on the training
  /// renders, docs/LOOPS.md).
  std::size_t candidates = 5;
  /// Lowe's ratio test, best / second-best descriptor distance (Lowe 2004: 0.8).
  double ratio = 0.8;
  /// RANSAC epipolar distance, pixels: ORB-SLAM2's fundamental-matrix test, chi2(1 dof, 95%)
  /// 3.84 at sigma 1 px, sqrt = 1.96 px.
  double ransac_threshold_px = 1.96;
  /// RANSAC confidence (OpenCV's default for findFundamentalMat).
  double ransac_confidence = 0.99;
  /// Inliers for a verified candidate (ORB-SLAM2's loop closing needs 20 Sim3 inliers; our
  /// default chosen on the training renders, docs/LOOPS.md).
  int min_inliers = 20;
  /// Planar look-alikes: the same facade texture on another building gives matches on one
  /// plane, which a fundamental matrix fits as well as a real revisit. A candidate whose
  /// homography inliers exceed this fraction of its fundamental-matrix inliers is rejected
  /// (1: no planar test; ORB-SLAM2's initialiser picks H over F by the same comparison of the
  /// two models' support, ratio R_H > 0.45; our default chosen on the training renders).
  double max_planar_ratio = 1.0;
  /// RANSAC reprojection threshold of the homography, pixels: ORB-SLAM2's chi2(2 dof, 95%)
  /// 5.99 at sigma 1 px, sqrt = 2.45 px.
  double homography_threshold_px = 2.45;
  /// Which verified candidate is reported: false, the first that passes (best score first,
  /// as ORB-SLAM2's loop closing takes the first candidate its Sim3 accepts); true, the one
  /// with the most inliers among the `candidates` verified (all are then verified), which
  /// prefers the nearest view of a place seen from several stored frames (ours; chosen on
  /// the training renders, docs/LOOPS.md).
  bool most_inliers = false;
  /// Features of each frame used, the first N (ORB: strongest first; 0: all). Matching costs
  /// N^2 descriptor distances (ours; chosen on the training renders, docs/LOOPS.md).
  std::size_t max_features = 0;
  /// Binary descriptors: largest Hamming distance of a match (ORB-SLAM2's ORBmatcher::TH_LOW).
  int max_hamming = 50;
  /// With `features` kBoth: inliers the merged geometric set needs besides the `min_inliers`
  /// of the ORB set (ours; chosen on the training renders, docs/LOOPS.md, fifth round).
  int min_geometric_inliers = 12;
  /// Smallest fraction of the matches that are fundamental-matrix inliers (0: no test). A
  /// true revisit explains most of its ratio-test matches; a look-alike street matched by
  /// its repeated texture also matches many points that no single geometry explains (ours;
  /// chosen on the training renders, docs/LOOPS.md, fifth round).
  double min_inlier_ratio = 0;
  /// With `features` kBoth: a candidate whose merged geometric set fails (a small SuperPoint
  /// set, e.g. about 105 keypoints at width 320, gives a true revisit too few ratio-test
  /// matches for a RANSAC) still passes when its ORB set alone has at least this many
  /// inliers; 0: off, both sets must pass (ours; chosen on the training renders,
  /// docs/LOOPS.md, sixth round).
  int min_orb_only_inliers = 0;
  /// With `features` kBoth: Lowe's ratio for the merged geometric set (the ORB set keeps
  /// `ratio`). About 105 points leave few ratio-test matches between two views of one place;
  /// a looser ratio keeps more for its RANSAC (Lowe 2004's 0.8 as `ratio`; docs/LOOPS.md,
  /// sixth round).
  double geometric_ratio = 0.8;
  /// The geometric set verification matches: 0, the merged SuperPoint set of the triple that
  /// the geometric words come from (the paper's set, about 105 points at width 320); W > 0,
  /// the centre frame's own SuperPoint keypoints at working width W, unfiltered (no
  /// diversity filter, no triple merge), for verification only: the words keep the paper's
  /// set. Read where the features are made (verification_set.h), not by the verifier
  /// (ours; docs/LOOPS.md, seventh round).
  int geometric_width = 0;
  /// With `features` kBoth: the merged geometric set is judged only when the query's and the
  /// candidate's each hold at least this many points; below it (a low-texture place, where
  /// even two consecutive HGI frames give under min_geometric_inliers inliers) the ORB set
  /// alone decides, with max(min_inliers, min_orb_only_inliers) inliers. 0: always judged
  /// (ours; LoopSettings picks the default measured on the training renders, docs/LOOPS.md,
  /// ninth round).
  int min_geometric_points = 0;
};

/// The merged geometric features a stored frame keeps for verification.
struct VerificationFeatures {
  std::vector<cv::Point2f> points;
  /// CV_32F, one L2-normalised row per point (geometric set), or CV_8U, one binary descriptor
  /// per row (ORB).
  cv::Mat descriptors;
  /// Memory the features take (points and descriptors).
  std::size_t bytes() const;
  bool empty() const { return points.empty(); }
};

struct VerificationResult {
  int matches = 0;  ///< mutual nearest neighbours passing the ratio test
  int inliers = 0;  ///< of those, consistent with the RANSAC fundamental matrix
  /// Of the matches, consistent with a RANSAC homography (computed only for the planar test,
  /// max_planar_ratio < 1, once `inliers` reaches min_inliers; else 0).
  int homography_inliers = 0;
  /// With kBoth: fundamental-matrix inliers of the merged geometric set (-1: not computed).
  int geometric_inliers = -1;
  /// With kBoth: false when a frame's merged geometric set was too small to be judged
  /// (min_geometric_points), so the ORB set alone decided.
  bool geometric_judged = true;
};

/// The first `max_features` of `features` (all for 0).
VerificationFeatures FirstFeatures(const VerificationFeatures& features, std::size_t max_features);

/// Matches the first `max_features` of `query` to those of `candidate` (L2 on float descriptors, Hamming on binary ones; both must
/// be of one kind) and counts the fundamental-matrix inliers (0 with fewer than the 8 matches
/// the 8-point estimate needs).
VerificationResult VerifyPair(const VerificationFeatures& query, const VerificationFeatures& candidate,
                              const VerificationSettings& settings);

/// Enough fundamental-matrix inliers, a large enough inlier ratio, not explained by one plane
/// (max_planar_ratio) and, with kBoth, enough inliers of the geometric set too (or, with
/// min_orb_only_inliers, that many ORB inliers instead; or, where the geometric set was too
/// small to judge, max(min_inliers, min_orb_only_inliers) ORB inliers).
bool Passes(const VerificationResult& result, const VerificationSettings& settings);

/// The verification stage of a detector: keeps each stored frame's features (when enabled)
/// and verifies candidates against them. Entries are numbered in storage order, as in the
/// detectors' databases.
class CandidateVerifier {
 public:
  explicit CandidateVerifier(const VerificationSettings& settings = {}) : settings_(settings) {}
  bool enabled() const { return settings_.enabled; }
  /// How many candidates to verify per query (1 when disabled: the best is taken unverified).
  std::size_t candidates() const { return settings_.enabled ? settings_.candidates : 1; }
  /// Keeps the first `max_features` of the frame's feature set(s) these settings verify with
  /// (its merged geometric set and the ORB features of its centre frame).
  void store(const VerificationFeatures& geometric, const VerificationFeatures& orb);
  /// Verifies the query (its two sets, as for store) against stored entry `entry`. With
  /// kBoth the ORB set gives `inliers` and is matched only when the geometric set (matched
  /// first, the cheaper) passed, or failed with min_orb_only_inliers on (then the ORB set
  /// alone must reach that many); otherwise `inliers` and `matches` stay 0. A geometric set
  /// under min_geometric_points in either frame is not matched (geometric_judged false,
  /// geometric_inliers -1) and the ORB set alone is. `to_beat`: the
  /// inliers of the candidate chosen so far (most-inliers choice); a candidate with no more
  /// matches than that cannot replace it, so its RANSAC is skipped (inliers 0).
  VerificationResult verify(const VerificationFeatures& geometric, const VerificationFeatures& orb,
                            std::size_t entry, int to_beat = 0) const;
  /// What `to_beat` is after `chosen` (0 when none is chosen or the first passing one is kept).
  int toBeat(const VerificationResult* chosen) const {
    return chosen != nullptr && settings_.most_inliers ? chosen->inliers : 0;
  }
  bool passes(const VerificationResult& result) const { return Passes(result, settings_); }
  /// Whether `result`, a passing candidate, replaces `so_far`, the one chosen so far (nullptr:
  /// none), and whether verifying more candidates can change the choice.
  bool prefers(const VerificationResult& result, const VerificationResult* so_far) const {
    return so_far == nullptr || (settings_.most_inliers && result.inliers > so_far->inliers);
  }
  bool verifiesAll() const { return settings_.most_inliers; }
  /// Memory the stored features take.
  std::size_t storedBytes() const;

 private:
  VerificationSettings settings_;
  /// Per stored entry: the ORB set for kOrb and kBoth, the geometric set for kGeometric.
  std::vector<VerificationFeatures> stored_;
  /// Per stored entry with kBoth: the geometric set.
  std::vector<VerificationFeatures> stored_geometric_;
};

}  // namespace hgi::loop
