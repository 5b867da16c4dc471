#pragma once
// Loop-detector output as a CSV file with a header line:
//   query_frame,match_frame,score
//   12,-1,          <- no candidate (match -1 or empty)
//   903,14,0.41
// Columns are found by name, so extra columns are allowed; '#' lines are comments.

#include <string>
#include <vector>

namespace hgi::eval {

struct LoopDetection {
  long query = 0;
  long match = -1;  ///< -1: the detector had no candidate for this query
  double score = 0;
  int line = 0;  ///< 1-based line in the file, for messages

  bool has_candidate() const { return match >= 0; }
};

/// Throws InputError naming the file and line on a missing header, column or bad number.
std::vector<LoopDetection> ReadLoopDetections(const std::string& path);

void WriteLoopDetections(const std::string& path, const std::vector<LoopDetection>& detections);

}  // namespace hgi::eval
