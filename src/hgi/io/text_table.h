#pragma once
// Numeric text tables as the dataset formats use them: '#' comment lines, values separated by
// spaces or commas. Non-numeric content is an error naming the file and the line.

#include <string>
#include <vector>

namespace hgi::io {

struct TextRow {
  int line = 0;  ///< 1-based line number in the file
  std::vector<double> values;
};

struct TextTable {
  std::vector<TextRow> rows;
  bool comma_separated = false;
};

/// Reads every non-comment, non-empty line. When `first_numeric_columns` > 0 only that many
/// leading fields must be numbers and the rest are ignored (e.g. file names in rgb.txt).
TextTable ReadTextTable(const std::string& path, std::size_t first_numeric_columns = 0);

/// Splits a line into fields on spaces, tabs and commas.
std::vector<std::string> SplitFields(const std::string& line);

}  // namespace hgi::io
