#include "hgi/eval/loop_detections.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "hgi/util/error.h"

namespace hgi::eval {

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::size_t ColumnOf(const std::vector<std::string>& header, const std::string& name,
                     const std::string& path, int line) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw InputError(path, "line " + std::to_string(line) + ": header lacks column '" + name +
                             "' (expected query_frame,match_frame,score)");
}

double ParseNumber(const std::string& field, const std::string& path, int line) {
  const char* begin = field.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (field.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw InputError(path, "line " + std::to_string(line) + ": '" + field + "' is not a number");
  return v;
}

long ParseFrame(const std::string& field, const std::string& path, int line) {
  const double v = ParseNumber(field, path, line);
  if (v != std::floor(v) || v < -1)
    throw InputError(path, "line " + std::to_string(line) + ": '" + field +
                               "' is not a frame index (an integer, or -1 for none)");
  return static_cast<long>(v);
}

}  // namespace

std::vector<LoopDetection> ReadLoopDetections(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "file not found");
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open for reading");
  std::vector<LoopDetection> detections;
  std::vector<std::string> header;
  std::size_t query_col = 0, match_col = 0, score_col = 0;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const std::string trimmed = Trim(text);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const auto fields = SplitCommas(trimmed);
    if (header.empty()) {
      header = fields;
      query_col = ColumnOf(header, "query_frame", path, line);
      match_col = ColumnOf(header, "match_frame", path, line);
      score_col = ColumnOf(header, "score", path, line);
      continue;
    }
    if (fields.size() != header.size())
      throw InputError(path, "line " + std::to_string(line) + " has " +
                                 std::to_string(fields.size()) + " fields, the header has " +
                                 std::to_string(header.size()));
    LoopDetection d;
    d.line = line;
    d.query = ParseFrame(fields[query_col], path, line);
    if (d.query < 0) throw InputError(path, "line " + std::to_string(line) + ": negative query");
    const std::string& match = fields[match_col];
    d.match = match.empty() ? -1 : ParseFrame(match, path, line);
    const std::string& score = fields[score_col];
    if (d.has_candidate() || !score.empty()) d.score = ParseNumber(score, path, line);
    detections.push_back(d);
  }
  if (header.empty())
    throw InputError(path, "empty file (expected a query_frame,match_frame,score header)");
  return detections;
}

void WriteLoopDetections(const std::string& path, const std::vector<LoopDetection>& detections) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot open for writing");
  out << "query_frame,match_frame,score\n" << std::setprecision(9);
  for (const auto& d : detections) {
    out << d.query << ',' << d.match << ',';
    if (d.has_candidate()) out << d.score;
    out << '\n';
  }
  out.flush();
  if (!out) throw InputError(path, "write failed");
}

}  // namespace hgi::eval
