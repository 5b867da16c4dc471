#pragma once
// The path the camera's drift has grown over between two keyframes, for the correction-size
// bound of loop closing (CheckCorrection's travel). Ours, not ORB-SLAM2's.

#include <cstdint>
#include <memory>
#include <vector>

#include "hgi/slam/data/keyframe.h"

namespace hgi::slam {

/// Length (map units) of the shortest path from keyframe `first` to keyframe `last` through
/// the good keyframes of `keyframes` (sorted by id, as Map::keyFrames() gives them), whose
/// edges join consecutive keyframes by id and the two ends of every loop edge, each weighted
/// by the distance between the camera centres now. 0 when an end is not a good keyframe.
///
/// Why the shortest: a corrected loop has joined its ends, so the drift of a place seen
/// again is what grew since the latest loop that reaches it, not over the whole trajectory
/// between the two keyframes by id; a path through a loop edge costs only the small gap the
/// correction left between its ends.
double ShortestKeyFramePath(const std::vector<std::shared_ptr<KeyFrame>>& keyframes,
                            std::uint64_t first, std::uint64_t last);

}  // namespace hgi::slam
