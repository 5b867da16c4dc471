#pragma once
// "Nice" axis ticks (steps of 1, 2 or 5 times a power of ten) and their labels.

#include <string>
#include <vector>

namespace hgi::report {

struct AxisTicks {
  double step = 1;
  std::vector<double> values;  ///< tick positions inside [lo, hi]
  int decimals = 0;            ///< digits after the point that tell the ticks apart
};

/// About `target_count` ticks (at least 2 when lo < hi) covering [lo, hi].
AxisTicks NiceTicks(double lo, double hi, int target_count);

/// A tick label: fixed with `decimals` digits, or scientific for very large or small values.
std::string FormatTick(double value, int decimals, double step);

}  // namespace hgi::report
