#include "hgi/slam/match/matcher_settings.h"

namespace hgi::slam {

MatcherSettings MatcherSettings::FromSettings(const io::Settings& s) {
  MatcherSettings m;
  m.th_high = s.getInt("Matcher.thHigh", m.th_high);
  m.th_low = s.getInt("Matcher.thLow", m.th_low);
  m.histogram_bins = s.getInt("Matcher.histogramBins", m.histogram_bins);
  return m;
}

}  // namespace hgi::slam
