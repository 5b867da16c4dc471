#pragma once
// A fast 64-bit checksum for detecting corrupt or truncated files (not cryptographic). Four
// independent multiply-rotate lanes over 32-byte blocks keep it at memory speed, so verifying a
// large vocabulary costs milliseconds. The stream form gives the same value however the data
// is split into update() calls, so a file can be checked while it is read into its arrays.

#include <cstddef>
#include <cstdint>

namespace hgi::bow {

class ChecksumStream {
 public:
  ChecksumStream();
  void update(const void* data, std::size_t size);
  std::uint64_t finish() const;

 private:
  static constexpr int kLanes = 4;
  static constexpr std::size_t kBlock = kLanes * sizeof(std::uint64_t);
  void block(const unsigned char* bytes);

  std::uint64_t lanes_[kLanes];
  unsigned char pending_[kBlock];
  std::size_t pending_size_ = 0;
  std::uint64_t total_ = 0;
};

std::uint64_t Checksum64(const void* data, std::size_t size);

}  // namespace hgi::bow
