#pragma once
// One exception type for bad input: the message is a single line naming the file and the
// problem, printed by the CLI before a non-zero exit.

#include <stdexcept>
#include <string>

namespace hgi {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& path, const std::string& problem)
      : std::runtime_error(path.empty() ? problem : path + ": " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace hgi
