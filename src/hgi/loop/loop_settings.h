#pragma once
// The settings of all four detectors, read from the `Loop.*` keys of a settings file
// (defaults for absent keys), and the factory that builds a detector for a mode.

#include <array>
#include <memory>

#include "hgi/feature/hgi_features.h"
#include "hgi/io/settings.h"
#include "hgi/loop/bow_loop_detector.h"
#include "hgi/loop/hgi_loop_detector.h"
#include "hgi/loop/loop_words.h"
#include "hgi/loop/orb_loop_detector.h"

namespace hgi::loop {

struct LoopSettings {
  // Defaults measured on the training renders (docs/LOOPS.md, "Choosing the defaults").
  static constexpr std::size_t kTemporalWindow = 17;   ///< stored frames (50 frames / 3)
  static constexpr double kStorageThreshold = 0.72;    ///< fused similarity to the last stored
  /// Thresholds with geometric verification on (the default): the lowest at which the pooled
  /// precision of the training renders is at least 95% (docs/LOOPS.md, second round). HGI's
  /// since the sixth round: the highest pooled recall with every training render at
  /// precision >= 95%, over seven training renders (0.643 let an approach frame 6.6 m before
  /// the revisit of k07s2003 through; docs/LOOPS.md, sixth round).
  static constexpr double kHgiThreshold = 0.644;        ///< s_th on raw L1 scores
  static constexpr double kGeometricThreshold = 0.648;  ///< F(d) of the geometric mode
  static constexpr double kSalientThreshold = 0.637;    ///< F(d) of the salient mode
  /// Verification defaults, fifth round (docs/LOOPS.md, "Fifth round"), chosen on the pooled
  /// training renders (five renders, 702 loop queries, the KITTI 00/02/05 trajectories through
  /// the world of seed 2002 holding the look-alike streets the earlier two lacked): both
  /// feature sets must pass (all ORB features of the centre frame, 30 inliers; the merged
  /// SuperPoint set, 10 inliers), the verified candidate with the most ORB inliers of the top
  /// 5, no already-closed gating, and 3 consecutive queries whose candidates chain. The
  /// highest pooled recall at which every training render keeps precision >= 95%.
  static constexpr VerificationFeatureKind kVerificationFeatures = VerificationFeatureKind::kBoth;
  static constexpr std::size_t kVerificationMaxFeatures = 0;  ///< all
  static constexpr int kVerificationMinInliers = 30;          ///< of the ORB set
  static constexpr std::size_t kVerificationCandidates = 5;
  static constexpr bool kVerificationMostInliers = true;
  /// Already-closed gating off (DESIGN.md section 3 has it on): with the stronger
  /// verification it only cost recall on the training renders (docs/LOOPS.md, third round).
  static constexpr bool kSkipClosed = false;
  /// The geometric set's inliers with both sets; the inlier ratio test is off (true and
  /// look-alike candidates overlapped: 0.54-0.98 against 0.57-0.92 on k00s2002); 3
  /// consecutive queries (ORB-SLAM2's mnCovisibilityConsistencyTh) within 30 frames.
  static constexpr int kVerificationMinGeometricInliers = 10;
  static constexpr double kVerificationMinInlierRatio = 0;
  static constexpr std::size_t kConsistencyQueries = 3;
  static constexpr long kConsistencyMaxFrameGap = 30;
  /// Queries without a verified candidate a chain survives: 1 since the seventh round, the
  /// highest pooled recall with every training render at precision >= 95% (589 / 5 against
  /// 586 / 4 with 0 over the seven training renders; docs/LOOPS.md, seventh round).
  static constexpr std::size_t kConsistencyMaxMisses = 1;
  /// The ORB set alone when the merged SuperPoint set fails (0: off; docs/LOOPS.md, sixth
  /// round).
  static constexpr int kVerificationMinOrbOnlyInliers = 0;
  /// Lowe's ratio of the merged SuperPoint set (Lowe 2004's 0.8; docs/LOOPS.md, sixth round).
  static constexpr double kVerificationGeometricRatio = 0.8;
  /// The merged SuperPoint set is the verification's geometric set (0; a larger set of the
  /// centre frame at its own width was measured in docs/LOOPS.md, seventh round).
  static constexpr int kVerificationGeometricWidth = 0;
  /// Below 20 merged SuperPoint points in the query or the candidate the ORB set alone
  /// decides: over 16 training renders 15 more true loops and no false one (459 / 18 ->
  /// 474 / 18); each step above 20 adds true loops and false ones 6-9 m from the revisit
  /// (25: 481 / 21, 40: 487 / 26; docs/LOOPS.md, ninth round).
  static constexpr int kVerificationMinGeometricPoints = 20;
  /// The same rule without verification (`--no-verify` users pass these): HGI 0.655, one
  /// model 0.66 (docs/LOOPS.md, first round).
  static constexpr double kUnverifiedHgiThreshold = 0.655;
  static constexpr double kUnverifiedSingleModelThreshold = 0.66;
  /// SuperPoint working width of loop detection when neither --width nor the settings file's
  /// HGI.SuperPoint.width says otherwise (the time/PR trade-off of docs/LOOPS.md).
  static constexpr int kSuperPointWidth = 320;

  OrbLoopSettings orb;
  BowLoopSettings geometric;
  BowLoopSettings salient;
  HgiLoopSettings hgi;

  /// The defaults chosen on the training renders (docs/LOOPS.md).
  LoopSettings();
  /// Loop.temporalWindow, Loop.skipClosed, Loop.storageThreshold, Loop.normaliser, Loop.geometricNormaliser,
  /// Loop.salientNormaliser, Loop.quantile, Loop.verify, Loop.verify.candidates,
  /// Loop.verify.minInliers, Loop.verify.ratio, Loop.verify.ransacThreshold,
  /// Loop.verify.features, Loop.verify.maxFeatures, Loop.verify.maxHamming,
  /// Loop.verify.maxPlanarRatio, Loop.verify.mostInliers, Loop.verify.minGeometricInliers,
  /// Loop.verify.minInlierRatio, Loop.verify.minOrbOnlyInliers, Loop.verify.geometricRatio,
  /// Loop.verify.geometricWidth, Loop.consistency, Loop.consistencyMisses, Loop.consistencyFrames,
  /// Loop.hgi.threshold, Loop.geometric.threshold,
  /// Loop.salient.threshold, Loop.orb.threshold, Loop.orb.storageThreshold,
  /// Loop.orb.consistency.
  static LoopSettings FromSettings(const io::Settings& settings);
  /// The same keys read over `base` instead of the defaults.
  static LoopSettings FromSettings(const io::Settings& settings, LoopSettings base);
  /// The defaults without the detector's own geometric verification, with the thresholds
  /// chosen for that (kUnverifiedHgiThreshold, kUnverifiedSingleModelThreshold): the HGI
  /// thread of SLAM when loop closing alone verifies (HGI.thread.verify: 0).
  static LoopSettings Unverified();
  /// Throws InputError naming `origin` for values out of range.
  void validate(const std::string& origin) const;

  /// Sets the temporal window of every mode.
  void setTemporalWindow(std::size_t window);
  /// Sets the already-closed gating of every mode.
  void setSkipClosed(bool skip);
  /// Sets the storage threshold (fused similarity) of the geometric, salient and HGI modes.
  void setStorageThreshold(double threshold);
  /// Sets the normaliser kind of the geometric, salient and HGI modes.
  void setNormaliserKind(NormaliserKind kind);
  /// Sets the constant normaliser of the geometric model (geometric and HGI modes).
  void setGeometricNormaliser(double constant);
  void setSalientNormaliser(double constant);
  void setQuantile(double quantile);
  /// Sets the geometric verification of every mode (the ORB mode verifies the candidates that
  /// passed its consistency check).
  void setVerification(const VerificationSettings& verification);
  const VerificationSettings& verification() const { return hgi.verification; }
  /// Sets the temporal consistency of the geometric, salient and HGI modes (the ORB mode has
  /// its own, Loop.orb.consistency).
  void setConsistency(const ConsistencySettings& consistency);
  const ConsistencySettings& consistency() const { return hgi.consistency; }

 private:
  /// The gating of every mode, ORB first (the setters above apply one value to all of them).
  std::array<GatingSettings*, 4> gatings() { return {&orb.gating, &geometric.gating, &salient.gating, &hgi.gating}; }
};

/// The HGI feature settings of loop detection: the file's HGI.* keys with SuperPoint at `width`
/// when it is >= 0 (--width), else at the file's HGI.SuperPoint.width, else at
/// LoopSettings::kSuperPointWidth. Throws InputError naming the file for an invalid HGI.* value,
/// --width for an invalid `width`.
feature::HgiFeatureSettings LoopFeatureSettings(const io::Settings& settings, int width);

std::unique_ptr<LoopDetector> CreateLoopDetector(LoopMode mode, const LoopSettings& settings,
                                                 const LoopVocabularies& vocabularies);

}  // namespace hgi::loop
