#include "hgi/slam/init/initializer_settings.h"

namespace hgi::slam {

InitializerSettings InitializerSettings::FromSettings(const io::Settings& s) {
  InitializerSettings o;
  o.min_matches = s.getInt("Initializer.minMatches", o.min_matches);
  o.match_window = static_cast<float>(s.getDouble("Initializer.matchWindow", o.match_window));
  o.exhaustive_matching = s.getBool("Initializer.exhaustiveMatching", o.exhaustive_matching);
  o.ransac_iterations = s.getInt("Initializer.ransacIterations", o.ransac_iterations);
  o.refit_rounds = s.getInt("Initializer.refitRounds", o.refit_rounds);
  o.essential_fundamental =
      s.getBool("Initializer.essentialFundamental", o.essential_fundamental);
  o.homography_score_ratio =
      static_cast<float>(s.getDouble("Initializer.homographyScoreRatio", o.homography_score_ratio));
  o.min_parallax_deg =
      static_cast<float>(s.getDouble("Initializer.minParallax", o.min_parallax_deg));
  o.min_triangulated = s.getInt("Initializer.minTriangulated", o.min_triangulated);
  o.ransac_seed = static_cast<std::uint32_t>(
      s.getInt("Initializer.ransacSeed", static_cast<int>(o.ransac_seed)));
  return o;
}

}  // namespace hgi::slam
