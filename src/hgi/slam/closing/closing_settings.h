#pragma once
// Loop closing; defaults are ORB-SLAM2's (LoopClosing.cc, Sim3Solver.cc, Optimizer.cc).

#include <cstddef>

#include "hgi/io/settings.h"
#include "hgi/slam/closing/pose_graph.h"

namespace hgi::slam {

/// The ORB bag-of-words candidate source (LoopClosing::DetectLoop, DetectLoopCandidates).
struct OrbLoopSourceSettings {
  /// No loop is searched before the map has this many keyframes, nor within this many
  /// keyframes after the last loop (mnId < mLastLoopKFid + 10, KeyFramesInMap() <= 10).
  std::size_t min_keyframes = 10;
  float min_common_words_ratio = 0.8f;  ///< candidates share 0.8 of the most shared words
  float min_accumulated_ratio = 0.75f;  ///< groups above 0.75 of the best accumulated score
  std::size_t group_covisibles = 10;    ///< GetBestCovisibilityKeyFrames(10) per candidate
  int consistency_threshold = 3;        ///< mnCovisibilityConsistencyTh: three keyframes in a row
  /// Diagnostics, not ORB-SLAM2's: keep every query's word-sharing keyframes and the stage that
  /// dropped each (loop_queries.csv; memory grows with queries x keyframes, so off by default).
  bool record_queries = false;

  static OrbLoopSourceSettings FromSettings(const io::Settings& s);
};

struct Sim3RansacSettings {
  double probability = 0.99;  ///< SetRansacParameters(0.99, 20, 300)
  int min_inliers = 20;
  int max_iterations = 300;
  int iterations_per_call = 5;  ///< ComputeSim3 iterates each candidate 5 times per round
  double chi2 = 9.210;          ///< inlier bound (2 dof, 99%) times the level's sigma^2
};

/// ORB-SLAM3's verification of a loop with the query's covisible keyframes
/// (LoopClosing::DetectCommonRegionsFromBoW with DetectCommonRegionsFromLastKF).
struct CovisibleVerificationSettings {
  std::size_t keyframes = 10;  ///< GetBestCovisibilityKeyFrames(nNumCovisibles = 10)
  /// A covisible keyframe verifies the loop with this many projected matches
  /// (DetectCommonRegionsFromLastKF: nProjMatches = 30).
  int min_matches = 30;
  /// The loop needs this many verifying keyframes (ORB-SLAM3: nNumKFs >= 3, counted over the
  /// query's covisibles and, when fewer, the next keyframes). 0 turns the check off.
  int min_keyframes = 3;
  float radius = 3.0f;         ///< FindMatchesByProjection: SearchByProjection(..., 3, 1.5)
  float hamming_ratio = 1.5f;  ///< the same call: best distance <= TH_LOW * 1.5
};

/// ORB-SLAM3's temporal confirmation (LoopClosing::NewDetectCommonRegions with
/// DetectAndReffineSim3FromLastKF): a verified loop is corrected only once the next keyframes
/// find it again. ORB-SLAM3 skips it when 3 covisible keyframes verify, which the renders'
/// look-alike streets pass from 10 of 10, so here it can be asked for always.
struct LoopConfirmationSettings {
  /// Next keyframes that must find the loop again before it is corrected (ORB-SLAM3: 1 when the
  /// covisible keyframes do not verify it). 0: corrected at once, as ORB-SLAM2. Default 1, with
  /// the BoW region (above): on the training renders it dropped the four look-alikes that passed
  /// verification with the region (k06s2001's 823 -> 15, 33 m, 38 optimised inliers of the 50
  /// needed; three of k00s2002, 83-89 m) and every revisit was still corrected (docs/SLAM.md,
  /// "The region with temporal confirmation, the default"). Alone, without the region, it
  /// stopped no look-alike (k07s2006's 231 -> 174 was found again; the correction bounds stop it).
  int keyframes = 1;
  /// The pending loop is dropped after this many next keyframes in a row that do not find it
  /// (mnLoopNumNotFound >= 2).
  int max_misses = 2;
  int min_projected = 30;  ///< nProjMatches: matches with the carried similarity
  /// nProjOptMatches: inliers of OptimizeSim3 on them (ORB-SLAM3 takes more than 50)
  int min_optimised = 50;
  int min_reprojected = 100;   ///< nProjMatchesRep: matches with the optimised similarity
  float radius = 3.0f;         ///< FindMatchesByProjection: SearchByProjection(..., 3, 1.5)
  float hamming_ratio = 1.5f;  ///< the same call: best distance <= TH_LOW * 1.5
  // OptimizeSim3 runs with verification's sim3_optimization_* (ORB-SLAM3: th2 10 in both).
};

/// Ours, not ORB-SLAM's: the absolute match counts of verification and confirmation (80
/// projected, 50 optimised, 100 reprojected) are ORB-SLAM3's, set for full-resolution frames.
/// A keyframe of a low-texture place holds few map points, and a true revisit there finds fewer
/// matches than any look-alike street needs. Each count may then also pass as a fraction of the
/// keyframe's map points (KeyFrame::trackedMapPoints(1) at that moment), never below
/// min_scale of the absolute count. A fraction of 0 leaves that count absolute. Chosen on the
/// training renders' verifications and confirmations (docs/SLAM.md, "Low texture: counts as a
/// fraction of the keyframe's points"); each fraction lies between the look-alikes' largest and
/// the true low-texture revisits' smallest.
struct LowTextureSettings {
  /// Of the query's points: min_projected_matches, and the fused count at the correction.
  /// Look-alikes (> 20 m) at most 0.25 of the query's points; true revisits under 80 matches
  /// 0.13-1.12, those of the low-texture 07 worlds 0.42 and more.
  double projected_fraction = 0.4;
  /// Of the next keyframe's points: the confirmation's optimised inliers. Look-alikes under 50
  /// at most 0.088 (on 429-550 points), true revisits under 50 in the 07 worlds 0.14-0.27
  /// (126-239 points); a look-alike could pass on fewer than 50 / 0.15 = 333 points only.
  double optimised_fraction = 0.15;
  /// Of the next keyframe's points: the confirmation's reprojected matches. Look-alikes at most
  /// 0.29 (all above 100), true confirmations 0.41-0.75.
  double reprojected_fraction = 0.35;
  /// The lowest a count may fall, as a fraction of the absolute: 0.4 of 50 optimised inliers is
  /// verification's own minimum of Sim(3) inliers (ORB-SLAM2's nInliers >= 20).
  double min_scale = 0.4;

  /// The count `absolute` asks for, at `fraction` of a keyframe's `points`.
  int Threshold(int absolute, double fraction, int points) const;
};

struct LoopClosingSettings {
  OrbLoopSourceSettings orb;
  Sim3RansacSettings ransac;
  // Verification (LoopClosing::ComputeSim3).
  float bow_nn_ratio = 0.75f;  ///< ORBmatcher matcher(0.75, true)
  int min_bow_matches = 20;    ///< candidates with fewer BoW matches are discarded
  /// The BoW matches are searched in the candidate and this many of its best covisible
  /// keyframes, each point once, the Sim(3) solved against the keyframe with the most (ORB-SLAM3
  /// DetectCommonRegionsFromBoW: nNumCovisibles = 10); min_bow_matches then counts the union.
  /// 0: the candidate alone (ORB-SLAM2's ComputeSim3). On by default together with the temporal
  /// confirmation (below), as ORB-SLAM3 runs them, chosen on the training renders (docs/SLAM.md,
  /// "The region with temporal confirmation, the default"): the region closes the revisits the
  /// candidate alone misses when the early map's keyframes hold few points (KITTI 07's), and lets
  /// more look-alikes through (k06s2001's 823 -> 15, 33 m apart, verified), which the confirmation
  /// drops.
  std::size_t bow_candidate_covisibles = 10;
  // With the region (bow_candidate_covisibles > 0), ORB-SLAM3's DetectCommonRegionsFromBoW:
  int region_ransac_min_inliers = 15;  ///< SetRansacParameters(0.99, nBoWInliers = 15, 300)
  /// The region's points projected with the RANSAC similarity: SearchByProjection(..., 8, 1.5)
  /// (ours within TH_LOW, where ORB-SLAM3 allows 1.5 TH_LOW, so no looser).
  float region_guided_radius = 8.0f;
  int region_min_guided_matches = 50;    ///< nProjMatches = 50 before OptimizeSim3
  float sim3_search_radius = 7.5f;       ///< SearchBySim3(..., 7.5)
  double sim3_optimization_chi2 = 10.0;  ///< OptimizeSim3(..., th2 = 10)
  int sim3_optimization_iterations = 5;  ///< first pass; 10 more when outliers were dropped
  int sim3_refine_iterations = 10;
  int min_sim3_inliers = 20;        ///< nInliers >= 20 after OptimizeSim3
  float projection_radius = 10.0f;  ///< SearchByProjection(mpCurrentKF, mScw, ..., 10)
  /// The loop is accepted with this many matches once the loop's points are projected.
  /// ORB-SLAM2 takes 40 (nTotalMatches >= 40); ORB-SLAM3 80 (DetectCommonRegionsFromBoW:
  /// nProjOptMatches = 80, counted within 5 px where we count within 10, so ours is no
  /// stricter). ORB-SLAM3's: on the training render k00s2002 every true loop had 122 or more.
  int min_projected_matches = 80;
  /// Ours, not ORB-SLAM2's: the correction may move the query keyframe by at most this
  /// fraction of the path the keyframes travelled since the matched one (drift grows with the
  /// path; a place that only looks the same, as the renders' repeated facades, is far off).
  /// 0.2 lies in the gap of the training renders' candidate tables (docs/SLAM.md, "False loops
  /// at the automatic factor"): true loops 0.024-0.106, look-alikes 0.26 and more (0.3 before,
  /// from the KITTI 06/07 look-alikes at 1.0). 0 turns the check off.
  double max_correction_per_travel = 0.2;
  /// Ours, not ORB-SLAM2's: the correction may turn the query keyframe by at most this many
  /// degrees. A true loop corrects drift, and monocular drift in rotation is a few degrees over
  /// a loop; a look-alike elsewhere faces elsewhere. Chosen on the training renders' candidate
  /// tables (docs/SLAM.md, "False loops at the automatic factor"): true loops 0.4-2.0 degrees
  /// (k00s2002, k06s2001, k07s2001, k07s2003, k07s2005), an approach match 10.7 m short 6.2;
  /// look-alikes with 80 projected matches or more 1.0-126. 10 is five times the largest true
  /// one. 0 turns the check off.
  double max_correction_rotation_deg = 10.0;
  CovisibleVerificationSettings covisible;
  LoopConfirmationSettings confirmation;
  LowTextureSettings low_texture;
  // Correction (CorrectLoop, SearchAndFuse, OptimizeEssentialGraph).
  float fuse_radius = 4.0f;        ///< matcher.Fuse(pKF, cvScw, mvpLoopMapPoints, 4, ...)
  float fuse_nn_ratio = 0.8f;      ///< ORBmatcher matcher(0.8)
  int essential_min_weight = 100;  ///< minFeat: covisibility edges of the essential graph
  /// The essential graph's solver (the LoopClosing.essential* keys below), with the loop
  /// closing's defaults (EssentialSolverDefaults), measured on bench/pose_graph_bench's
  /// 2600-keyframe graph (32k edges, KITTI 00's last corrections; docs/SLAM.md "Essential graph
  /// at 2600 keyframes"):
  ///  - iterations (essentialIterations) 20: ORB-SLAM2's optimizer.optimize(20);
  ///  - library (essentialSolver) suite_sparse: CHOLMOD, g2o's CholmodSolver in ORB-SLAM2, or
  ///    eigen: 4.6 s against 6.8 s CPU at Ceres' defaults, the same steps;
  ///  - initial_trust_region_radius (essentialTrustRegion) 1e8: the graph is close to linear,
  ///    and a near Gauss-Newton start ends in 4 iterations where Ceres' default (1e4) takes 14,
  ///    at the same cost (0.4631) and trajectory (5 mm of map units apart);
  ///  - function_tolerance (essentialFunctionTolerance) 1e-4: ORB-SLAM2 always runs 20; 1e-4
  ///    saves the last of Ceres' default 1e-6's 5 iterations (1.16 s against 1.70 s CPU), the
  ///    trajectory 5.3 mm of map units from the 14-iteration one (1e-6: 4.1 mm);
  ///  - strategy (essentialStrategy) lm: ORB-SLAM2's g2o Levenberg, or dogleg (1.31 s, its
  ///    trajectory 0.12 map units from the converged one);
  ///  - threads (essentialSolveThreads) 1: a parallel cost sum may round differently run to
  ///    run, and sequential runs stay reproducible; the Jacobians are a fifth of the solve, and
  ///    2 threads took more CPU (1.34 s) on the bench. CHOLMOD's OpenMP threads are its own.
  PoseGraphSettings essential_solver = EssentialSolverDefaults();
  static PoseGraphSettings EssentialSolverDefaults();
  /// LoopClosing.essentialUpdateThreads: threads moving the map points after the graph. Local
  /// mapping is stopped during the correction (ORB-SLAM2's CorrectLoop), so its core is free.
  int essential_update_threads = 2;
  int global_ba_iterations = 10;    ///< RunGlobalBundleAdjustment: GlobalBundleAdjustemnt(10)
  bool global_ba = true;            ///< off only for experiments
  std::size_t queue_capacity = 64;  ///< keyframes waiting for loop detection

  static LoopClosingSettings FromSettings(const io::Settings& s);
};

}  // namespace hgi::slam
