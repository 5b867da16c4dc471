#include "hgi/bow/file_bytes.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "hgi/util/error.h"

namespace hgi::bow {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;
}  // namespace

FileReader::FileReader(const std::string& path) : path_(path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a file");
  file_.reset(std::fopen(path.c_str(), "rb"));
  if (!file_) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  if (std::fseek(file_.get(), 0, SEEK_END) == 0) {
    const long size = std::ftell(file_.get());
    size_ = size > 0 ? static_cast<std::uint64_t>(size) : 0;
  }
  std::rewind(file_.get());
}

void FileReader::read(void* out, std::size_t bytes) {
  if (bytes > 0 && std::fread(out, 1, bytes, file_.get()) != bytes)
    throw InputError(path_, "truncated or unreadable");
}

std::string ReadFileBytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a file");
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  std::string bytes;
  if (std::fseek(file.get(), 0, SEEK_END) == 0) {
    const long size = std::ftell(file.get());
    if (size > 0) bytes.resize(static_cast<std::size_t>(size));
    std::rewind(file.get());
  }
  const std::size_t read =
      bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), file.get());
  if (read != bytes.size() || std::ferror(file.get())) throw InputError(path, "read failed");
  return bytes;
}

void WriteFileBytes(const std::string& path, const std::string& bytes) {
  const std::string temporary = path + ".partial";
  {
    File file(std::fopen(temporary.c_str(), "wb"));
    if (!file) throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
    if (std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size() ||
        std::fflush(file.get()) != 0) {
      std::remove(temporary.c_str());
      throw InputError(path, "write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::remove(temporary.c_str());
    throw InputError(path, "cannot write: " + ec.message());
  }
}

}  // namespace hgi::bow
