#include "hgi/slam/hgi/hgi_settings.h"

#include "hgi/util/error.h"

namespace hgi::slam {

HgiSlamSettings HgiSlamSettings::FromSettings(const io::Settings& s) {
  HgiSlamSettings o;
  const int queue = s.getInt("HGI.thread.queueTriples", static_cast<int>(o.thread.queue_triples));
  if (queue < 1) throw InputError("HGI.thread.queueTriples", "must be at least 1");
  o.thread.queue_triples = static_cast<std::size_t>(queue);
  o.thread.nice_increment = s.getInt("HGI.thread.niceIncrement", o.thread.nice_increment);
  if (o.thread.nice_increment < 0 || o.thread.nice_increment > 19)
    throw InputError("HGI.thread.niceIncrement", "must be 0 to 19");
  o.thread.verify = s.getBool("HGI.thread.verify", o.thread.verify);
  o.source.near_window_s = s.getDouble("HGI.source.nearWindow", o.source.near_window_s);
  o.source.match_window_s = s.getDouble("HGI.source.matchWindow", o.source.match_window_s);
  o.source.every_keyframe = s.getBool("HGI.source.everyKeyFrame", o.source.every_keyframe);
  o.source.max_keyframe_gap_s = s.getDouble("HGI.source.maxKeyFrameGap", o.source.max_keyframe_gap_s);
  const int neighbours = s.getInt("HGI.source.covisibleNeighbours",
                                  static_cast<int>(o.source.covisible_neighbours));
  if (neighbours < 0 || o.source.near_window_s < 0 || o.source.match_window_s < 0 || o.source.max_keyframe_gap_s < 0)
    throw InputError("HGI.source", "windows and neighbour counts must not be negative");
  o.source.covisible_neighbours = static_cast<std::size_t>(neighbours);
  return o;
}

}  // namespace hgi::slam
