#include "hgi/slam/mapping/mapping_settings.h"

namespace hgi::slam {

MappingSettings MappingSettings::FromSettings(const io::Settings& s) {
  MappingSettings o;
  o.triangulation_neighbours = static_cast<std::size_t>(s.getInt(
      "LocalMapping.triangulationNeighbours", static_cast<int>(o.triangulation_neighbours)));
  o.redundancy_ratio =
      static_cast<float>(s.getDouble("LocalMapping.redundancyRatio", o.redundancy_ratio));
  o.max_parallax_cos = s.getDouble("LocalMapping.maxParallaxCos", o.max_parallax_cos);
  o.fuse_duplicates = s.getBool("LocalMapping.fuseDuplicates", o.fuse_duplicates);
  o.cull_keyframes = s.getBool("LocalMapping.cullKeyFrames", o.cull_keyframes);
  o.covisibility.min_shared_points =
      s.getInt("Covisibility.minSharedPoints", o.covisibility.min_shared_points);
  o.min_found_ratio =
      static_cast<float>(s.getDouble("LocalMapping.minFoundRatio", o.min_found_ratio));
  o.triangulation_nn_ratio = static_cast<float>(
      s.getDouble("LocalMapping.triangulationNnRatio", o.triangulation_nn_ratio));
  o.triangulation_check_orientation =
      s.getBool("LocalMapping.triangulationCheckOrientation", o.triangulation_check_orientation);
  return o;
}

}  // namespace hgi::slam
