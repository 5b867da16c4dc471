#include "hgi/slam/mapping/mapping_settings.h"

namespace hgi::slam {

MappingSettings MappingSettings::FromSettings(const io::Settings& s) {
  MappingSettings o;
  o.triangulation_neighbours = static_cast<std::size_t>(s.getInt(
      "LocalMapping.triangulationNeighbours", static_cast<int>(o.triangulation_neighbours)));
  o.redundancy_ratio =
      static_cast<float>(s.getDouble("LocalMapping.redundancyRatio", o.redundancy_ratio));
  return o;
}

}  // namespace hgi::slam
