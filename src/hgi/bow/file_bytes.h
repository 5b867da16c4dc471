#pragma once
// Whole-file reads and writes for the vocabulary formats: one read of the file into one
// buffer (no mmap, so a file changed underneath cannot fault), one write out.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

namespace hgi::bow {

/// Sequential reads from a file straight into the caller's arrays.
class FileReader {
 public:
  /// Throws InputError when the file cannot be opened.
  explicit FileReader(const std::string& path);
  std::uint64_t size() const { return size_; }
  /// Throws InputError when fewer than `bytes` bytes are left.
  void read(void* out, std::size_t bytes);

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string path_;
  std::unique_ptr<std::FILE, Closer> file_;
  std::uint64_t size_ = 0;
};

/// The file's bytes; throws InputError when it cannot be opened or read.
std::string ReadFileBytes(const std::string& path);
/// Writes `bytes` to `path` through a temporary file renamed into place, so a failed write
/// never leaves a half-written vocabulary; throws InputError on failure.
void WriteFileBytes(const std::string& path, const std::string& bytes);

}  // namespace hgi::bow
