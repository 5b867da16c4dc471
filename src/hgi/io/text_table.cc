#include "hgi/io/text_table.h"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "hgi/util/error.h"

namespace hgi::io {

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string cur;
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == ',' || c == '\r') {
      if (!cur.empty()) fields.push_back(std::move(cur));
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) fields.push_back(std::move(cur));
  return fields;
}

TextTable ReadTextTable(const std::string& path, std::size_t first_numeric_columns) {
  if (!std::filesystem::exists(path)) throw InputError(path, "file not found");
  if (std::filesystem::is_directory(path)) throw InputError(path, "is a directory, expected a file");
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open for reading");
  TextTable table;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#' || line[first] == '%') continue;
    if (line.find(',') != std::string::npos) table.comma_separated = true;
    const auto fields = SplitFields(line);
    TextRow row;
    row.line = number;
    const std::size_t n = first_numeric_columns ? std::min(first_numeric_columns, fields.size()) : fields.size();
    for (std::size_t i = 0; i < n; ++i) {
      const char* begin = fields[i].c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(begin, &end);
      if (end == begin || *end != '\0' || errno == ERANGE)
        throw InputError(path, "line " + std::to_string(number) + ": '" + fields[i] + "' is not a number");
      row.values.push_back(v);
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace hgi::io
