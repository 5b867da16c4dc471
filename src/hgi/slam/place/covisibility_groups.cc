#include "hgi/slam/place/covisibility_groups.h"

#include <algorithm>
#include <unordered_set>

#include "hgi/slam/data/keyframe.h"

namespace hgi::slam {

std::vector<CovisibilityGroup> RankCovisibilityGroups(
    const std::vector<std::shared_ptr<KeyFrame>>& members,
    const std::unordered_map<std::uint64_t, double>& score_of, std::size_t covisibles,
    double min_accumulated_ratio, std::vector<double>* member_accumulated,
    double* best_accumulated_out) {
  std::vector<CovisibilityGroup> groups;
  double best_accumulated = 0;
  for (const auto& kf : members) {
    CovisibilityGroup g{kf, score_of.at(kf->id)};
    double best_score = g.accumulated;
    for (const auto& n : kf->bestCovisibles(covisibles)) {
      const auto it = score_of.find(n->id);
      if (it == score_of.end()) continue;
      g.accumulated += it->second;
      if (it->second > best_score) {
        best_score = it->second;
        g.best = n;
      }
    }
    best_accumulated = std::max(best_accumulated, g.accumulated);
    if (member_accumulated) member_accumulated->push_back(g.accumulated);
    groups.push_back(g);
  }
  if (best_accumulated_out) *best_accumulated_out = best_accumulated;
  std::sort(groups.begin(), groups.end(),
            [](const CovisibilityGroup& a, const CovisibilityGroup& b) {
              return a.accumulated != b.accumulated ? a.accumulated > b.accumulated
                                                    : a.best->id < b.best->id;
            });
  std::vector<CovisibilityGroup> out;
  std::unordered_set<std::uint64_t> taken;
  for (const auto& g : groups) {
    if (g.accumulated <= min_accumulated_ratio * best_accumulated) break;
    if (taken.insert(g.best->id).second) out.push_back(g);
  }
  return out;
}

}  // namespace hgi::slam
