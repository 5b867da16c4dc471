#pragma once
// Monocular map initialisation; defaults are ORB-SLAM2's (Tracking::MonocularInitialization,
// Initializer, Tracking::CreateInitialMapMonocular).

#include <cstdint>

#include "hgi/io/settings.h"

namespace hgi::slam {

struct InitializerSettings {
  /// Frames need more keypoints than this to start or continue an attempt (100).
  int min_keypoints = 100;
  /// Matches between the reference and the current frame needed to try a reconstruction (100).
  int min_matches = 100;
  float match_window = 100.0f;  ///< SearchForInitialization window (pixels, 100)
  float match_nn_ratio = 0.9f;  ///< ORBmatcher(0.9, true) for initialisation
  /// Match every keypoint, at every level, against every keypoint of the reference, instead of
  /// ORB-SLAM2's level-0 search in a window around the previous match. With forward motion the
  /// window search falls short: 85 matches between consecutive real KITTI frames (it needs
  /// 100), against 460 exhaustively; it costs a few milliseconds per frame until the map exists.
  bool exhaustive_matching = true;
  float exhaustive_nn_ratio = 0.8f;  ///< ratio test of the exhaustive search
  float sigma = 1.0f;                ///< keypoint noise in pixels (Initializer sigma = 1.0)
  int ransac_iterations = 200;       ///< Initializer max iterations (200)
  /// Least-squares re-fits of the best model on its inliers (0: ORB-SLAM2's plain RANSAC).
  int refit_rounds = 3;
  /// Score and keep fundamental matrices of camera motions: each RANSAC fit's K^T F K gets
  /// equal non-zero singular values (ProjectToEssential) before it is scored. ORB-SLAM2 scores
  /// the plain eight-point F and decomposes its E as it is; where the translation is small
  /// against the noise (a car starting slowly), that E is off an essential matrix by as much
  /// as the motion's own signal (singular values 0.86-0.95 apart on the start of the KITTI 07
  /// training render k07s2004), and the triangulation by its (R, t) leaves every inlier of the
  /// F over the 2-pixel reprojection bound: "0 points", parallax jumping between frames.
  bool essential_fundamental = true;
  std::uint32_t ransac_seed = 0;  ///< DUtils::Random::SeedRandOnce(0): reproducible
  /// Homography chosen when SH / (SH + SF) exceeds this. ORB-SLAM3's TwoViewReconstruction
  /// raised ORB-SLAM2's 0.40 to 0.50. A turning car with little translation (the start of
  /// KITTI 07) scores 0.40-0.47: at 0.40 every attempt picks an ambiguous homography and the map
  /// starts 40 frames late, at 0.50 the fundamental matrix initialises it at frame 6.
  float homography_score_ratio = 0.50f;
  float min_parallax_deg = 1.0f;          ///< Initialize(..., minParallax = 1.0)
  int min_triangulated = 50;              ///< Initialize(..., minTriangulated = 50)
  float homography_chi2 = 5.991f;         ///< CheckHomography th (2 dof, 95%)
  float fundamental_chi2 = 3.841f;        ///< CheckFundamental th (1 dof, 95%)
  float fundamental_score_chi2 = 5.991f;  ///< CheckFundamental thScore
  /// A reconstruction must triangulate this fraction of the model's inliers (0.9).
  float min_good_fraction = 0.9f;
  /// F: other motion hypotheses within this fraction of the best make it ambiguous (0.7).
  float ambiguous_solution_ratio_f = 0.7f;
  /// H: the second-best hypothesis must stay below this fraction of the best (0.75).
  float ambiguous_solution_ratio_h = 0.75f;
  /// Points with a smaller parallax cosine than this count as triangulated (0.99998).
  double max_parallax_cos = 0.99998;
  /// After the two-view bundle adjustment the second keyframe must track this many points.
  int min_tracked_after_ba = 100;
  int ba_iterations = 20;  ///< GlobalBundleAdjustemnt(map, 20)

  static InitializerSettings FromSettings(const io::Settings& s);
};

}  // namespace hgi::slam
