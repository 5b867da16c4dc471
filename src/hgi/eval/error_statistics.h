#pragma once
// Summary statistics of a vector of per-pose errors, with the definitions of evo's
// PE.get_all_statistics: population standard deviation, median of the two middle values for an
// even count, sse = sum of squares.

#include <cstddef>
#include <vector>

namespace hgi::eval {

struct ErrorStatistics {
  double rmse = 0;
  double mean = 0;
  double median = 0;
  double std = 0;  ///< population (divides by count), as numpy.std
  double min = 0;
  double max = 0;
  double sse = 0;
  std::size_t count = 0;
};

/// Statistics of `errors`; all zero with count 0 for an empty vector.
ErrorStatistics ComputeStatistics(const std::vector<double>& errors);

}  // namespace hgi::eval
