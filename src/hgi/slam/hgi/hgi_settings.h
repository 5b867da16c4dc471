#pragma once
// Settings of the HGI loop thread inside SLAM (DESIGN.md section 1): how much input the
// thread may hold back, and how its matches become loop-closing candidates.

#include <cstddef>

#include "hgi/io/settings.h"

namespace hgi::slam {

struct HgiThreadSettings {
  /// Whole triples the input queue holds (HGI.thread.queueTriples). Ours: two triples (0.6 s
  /// of 10 Hz input) absorb one slow triple; beyond that the thread is behind and tracking's
  /// new triples are dropped and counted instead of queued.
  std::size_t queue_triples = 2;
  /// Added to the HGI thread's nice value (HGI.thread.niceIncrement; Linux, 0: as the process),
  /// so that under CPU contention the thread that may skip yields to tracking and local
  /// mapping. Default 0: on the loaded 2-core machine 5 made the thread skip 977 of 1513
  /// KITTI 00 triples (602 at 0) and live tracking was lost about as often (docs/HGI_SLAM.md).
  int nice_increment = 0;
  /// Whether the thread's detector runs its own 2D geometric verification before it hands a
  /// match on (HGI.thread.verify). Off, it proposes the matches of the fused score and loop
  /// closing alone verifies them, as in the paper's Fig. 2, with the thresholds chosen without
  /// verification (loop::LoopSettings::Unverified; Loop.* keys in the file still win).
  /// Default on: off (with HGI.source.everyKeyFrame 1) it closed two more training revisits of
  /// the KITTI 07 trajectory (k07s2043, k07s2020), but in the demo's world, with its small
  /// vocabularies, it accepted 177 of 294 queries and loop closing took three loops 12-24 m
  /// off the revisit; the threshold without verification belongs to one vocabulary, the
  /// verification does not (docs/HGI_SLAM.md, "Session 14").
  bool verify = true;
};

struct HgiSourceSettings {
  /// HGI speaks for a keyframe when it stored a frame within this many seconds of it
  /// (HGI.source.nearWindow). Ours: 5 triples at 10 Hz, so a moving camera, which stores most
  /// HGI frames, is always covered, while a lagging thread or skipped triples fall back to ORB.
  double near_window_s = 1.5;
  /// An accepted HGI match goes to the keyframes whose time is within this many seconds of
  /// the HGI frame's (HGI.source.matchWindow), so the query keyframe sees the place the HGI
  /// frame matched even when the thread lags. Ours: ORB-SLAM2's longest keyframe gap
  /// (mMaxFrames = fps frames, 1 s), so every HGI frame has a keyframe inside it.
  double match_window_s = 1.0;
  /// Whether an accepted match goes to every keyframe in its window (HGI.source.everyKeyFrame)
  /// or only to the first one that queries after it arrives. ORB-SLAM's BoW source gives each
  /// keyframe of a revisit its own candidates, so a loop verified at one keyframe and not found
  /// again from the next (LoopClosing.confirmKeyFrames) can be verified anew there. Default off:
  /// on the training renders (k07s2003-2005, k06s2001) it changed no loop, and it gave a
  /// wrong-place match (k06s2001, 110 m) 4 verifications instead of 1 (all rejected); on KITTI
  /// 07 it did not close the revisit either (docs/HGI_SLAM.md, "Session 12"). With a shorter
  /// chain in the thread (Loop.consistency 1, or 2 with Loop.consistencyMisses 2) it closes
  /// k07s2043 but also a look-alike on k07s2013 (docs/HGI_SLAM.md, "Session 15"). Since the
  /// detector finds low-texture revisits (Loop.verify.minGeometricPoints), it closes KITTI 07's
  /// by a single confirmation inlier and changes no training render (k07s2020's revisit gets
  /// 16-42 of the 50 at every keyframe; docs/HGI_SLAM.md, "Session 16").
  bool every_keyframe = false;
  /// A matched HGI frame maps to the keyframe nearest in time only if it is this close
  /// (HGI.source.maxKeyFrameGap). Ours: twice ORB-SLAM2's longest keyframe gap (mMaxFrames =
  /// fps frames, 1 s).
  double max_keyframe_gap_s = 2.0;
  /// Covisible neighbours handed on with a mapped candidate (HGI.source.covisibleNeighbours):
  /// ORB-SLAM2 groups a candidate with its 10 best covisible keyframes
  /// (KeyFrameDatabase::DetectLoopCandidates).
  std::size_t covisible_neighbours = 10;
};

struct HgiSlamSettings {
  HgiThreadSettings thread;
  HgiSourceSettings source;
  static HgiSlamSettings FromSettings(const io::Settings& s);
};

}  // namespace hgi::slam
