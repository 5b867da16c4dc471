#pragma once
// Tracking, keyframe decision and relocalisation; defaults are ORB-SLAM2's monocular ones
// (Tracking.cc, values named after the variables there).

#include "hgi/io/settings.h"

namespace hgi::slam {

struct TrackingSettings {
  // Motion model (TrackWithMotionModel).
  float motion_model_radius = 15.0f;  ///< th = 15 for monocular
  int motion_model_min_matches = 20;  ///< retried with 2 th below this, then failure
  int min_map_matches = 10;           ///< nmatchesMap >= 10 after pose optimisation
  // Reference keyframe (TrackReferenceKeyFrame).
  float reference_nn_ratio = 0.7f;  ///< ORBmatcher(0.7, true)
  int reference_min_matches = 15;
  // Local map (UpdateLocalKeyFrames, SearchLocalPoints, TrackLocalMap).
  int max_local_keyframes = 80;
  int local_neighbours = 10;                       ///< GetBestCovisibilityKeyFrames(10)
  float frustum_min_view_cos = 0.5f;               ///< isInFrustum(pMP, 0.5)
  float local_nn_ratio = 0.8f;                     ///< ORBmatcher(0.8)
  float local_radius = 1.0f;                       ///< th = 1
  float local_radius_after_relocalisation = 5.0f;  ///< th = 5 within two frames of a relocalisation
  int local_min_inliers = 30;
  int local_min_inliers_after_relocalisation = 50;
  int frames_with_relocalisation_radius = 2;  ///< mnLastRelocFrameId + 2
  // Keyframe decision (NeedNewKeyFrame).
  /// Live input (ORB-SLAM2's behaviour): a monocular keyframe goes only to an idle local
  /// mapping (otherwise its bundle adjustment is interrupted and tracking carries on). Off for
  /// recordings: the keyframe is queued anyway and the next frame waits until local mapping has
  /// taken it, so tracking never runs ahead of the map however fast frames are read.
  bool live = false;
  int min_frames = 0;  ///< mMinFrames
  int max_frames = 0;  ///< mMaxFrames; 0 = the camera rate (ORB-SLAM2: fps, 30 if unknown)
  float keyframe_reference_ratio = 0.9f;  ///< thRefRatio for monocular
  int keyframe_min_inliers = 15;          ///< mnMatchesInliers > 15
  int keyframe_min_observations = 3;      ///< nMinObs (2 while the map has at most 2 keyframes)
  /// Lost with no more keyframes than this: the map is reset and initialised again.
  /// ORB-SLAM3's monocular rule (fewer than 10; ORB-SLAM2 reset at 5 or fewer): a young map
  /// lost for good otherwise leaves the rest of the sequence untracked, as on the KITTI 08
  /// render, lost at frame 40 with 7 keyframes.
  int reset_max_keyframes = 9;

  static TrackingSettings FromSettings(const io::Settings& s);
};

struct RelocalizationSettings {
  float nn_ratio = 0.75f;        ///< ORBmatcher(0.75, true) for SearchByBoW
  int min_matches = 15;          ///< candidates with fewer matches are discarded
  int pnp_iterations = 300;      ///< PnPsolver max iterations
  double pnp_confidence = 0.99;  ///< PnPsolver probability
  /// PnP RANSAC support needed before pose optimisation and the projection searches.
  /// ORB-SLAM2's PnPsolver minInliers is 10; 30 here, chosen on the training renders (KITTI
  /// 00/05 kidnap sequences and KITTI 02, seed 2002; docs/SLAM.md "Relocalisation"): every
  /// false relocalisation had 10-22 PnP inliers that the projection searches grew past 50 on
  /// a look-alike facade. True revisits accepted at 10 with 12-15 come back a few frames later
  /// with 34 or more (5-7 frames later on the natural revisits of KITTI 00).
  int pnp_min_inliers = 30;
  /// PnPsolver epsilon (SetRansacParameters(0.99, 10, 300, 4, 0.5, 5.991)): ORB-SLAM2's RANSAC
  /// needs max(minInliers, epsilon * matches) inliers, so half the BoW matches must agree.
  float pnp_min_inlier_ratio = 0.5f;
  /// PnP RANSAC inlier bound in pixels: sqrt(5.991) at level 1 of the pyramid (ORB-SLAM2 uses
  /// 5.991 sigma^2 per level).
  double pnp_reprojection_error = 2.94;
  int min_pose_inliers = 10;  ///< nGood < 10 after PoseOptimization: next candidate
  int target_inliers = 50;    ///< success when nGood >= 50
  float wide_radius = 10.0f;  ///< SearchByProjection(..., 10, 100)
  int wide_max_distance = 100;
  float narrow_radius = 3.0f;  ///< SearchByProjection(..., 3, 64)
  int narrow_max_distance = 64;
  int narrow_search_min_inliers = 30;  ///< the narrow search runs when nGood > 30
  float projection_nn_ratio = 0.9f;    ///< ORBmatcher matcher2(0.9, true)
  /// Trial after a relocalisation into a map of more than mMaxFrames keyframes: for this many
  /// frames no keyframe is made (ORB-SLAM2 blocks keyframes for mMaxFrames after a
  /// relocalisation in such a map; a smaller map needs its keyframes, and is trusted at once)
  /// and each frame must track the local map with
  /// Tracking's local_min_inliers_after_relocalisation. Lost within the trial, the
  /// relocalisation is withdrawn: its frames count as lost and nothing reached the map. A
  /// look-alike place mostly matches for one frame and then fails as the view moves on (the
  /// training renders, docs/SLAM.md "Relocalisation"). -1: the camera rate, ORB-SLAM2's
  /// mMaxFrames, the window in which it already asks 50 local-map inliers after a
  /// relocalisation; 0: no trial (ORB-SLAM2).
  int trial_frames = -1;

  static RelocalizationSettings FromSettings(const io::Settings& s);
};

}  // namespace hgi::slam
