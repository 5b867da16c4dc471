#include "hgi/report/axis_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hgi::report {

namespace {
// Beyond these magnitudes fixed notation gets too wide for an axis label.
constexpr double kScientificAbove = 1e6;
constexpr double kScientificBelow = 1e-4;
}  // namespace

AxisTicks NiceTicks(double lo, double hi, int target_count) {
  AxisTicks ticks;
  if (!(hi > lo)) hi = lo + 1;
  const double raw = (hi - lo) / std::max(1, target_count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  const double nice = fraction < 1.5 ? 1 : fraction < 3.5 ? 2 : fraction < 7.5 ? 5 : 10;
  ticks.step = nice * magnitude;
  ticks.decimals = std::max(0, -static_cast<int>(std::floor(std::log10(ticks.step) + 1e-9)));
  const double first = std::ceil(lo / ticks.step - 1e-9) * ticks.step;
  for (double v = first; v <= hi + ticks.step * 1e-9; v += ticks.step)
    ticks.values.push_back(std::abs(v) < ticks.step * 1e-9 ? 0.0 : v);
  return ticks;
}

std::string FormatTick(double value, int decimals, double step) {
  char buf[64];
  if (value != 0 && (std::abs(step) >= kScientificAbove || std::abs(step) < kScientificBelow))
    std::snprintf(buf, sizeof(buf), "%.2g", value);
  else
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}

}  // namespace hgi::report
