#include "hgi/bow/checksum.h"

#include <algorithm>
#include <cstring>

namespace hgi::bow {

namespace {

// Odd 64-bit constants with well-mixed bits (the first is 2^64 / golden ratio).
constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
constexpr std::uint64_t kMixA = 0xC2B2AE3D27D4EB4FULL;
constexpr std::uint64_t kMixB = 0x165667B19E3779F9ULL;
constexpr int kLaneRotation = 31;

std::uint64_t RotateLeft(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }

std::uint64_t Lane(std::uint64_t state, std::uint64_t word) {
  return RotateLeft(state ^ (word * kMixA), kLaneRotation) * kGolden;
}

// Final avalanche: every input bit affects every output bit.
std::uint64_t Avalanche(std::uint64_t h) {
  h ^= h >> 33;
  h *= kMixA;
  h ^= h >> 29;
  h *= kMixB;
  h ^= h >> 32;
  return h;
}

}  // namespace

ChecksumStream::ChecksumStream() : lanes_{kGolden, kMixA, kMixB, kGolden ^ kMixA}, pending_{} {}

void ChecksumStream::block(const unsigned char* bytes) {
  for (int i = 0; i < kLanes; ++i) {
    std::uint64_t word;
    std::memcpy(&word, bytes + std::size_t(i) * sizeof(word), sizeof(word));
    lanes_[i] = Lane(lanes_[i], word);
  }
}

void ChecksumStream::update(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  total_ += size;
  if (pending_size_ > 0) {
    const std::size_t take = std::min(size, kBlock - pending_size_);
    std::memcpy(pending_ + pending_size_, bytes, take);
    pending_size_ += take;
    bytes += take;
    size -= take;
    if (pending_size_ < kBlock) return;
    block(pending_);
    pending_size_ = 0;
  }
  for (; size >= kBlock; bytes += kBlock, size -= kBlock) block(bytes);
  std::memcpy(pending_, bytes, size);
  pending_size_ = size;
}

std::uint64_t ChecksumStream::finish() const {
  std::uint64_t h = total_ * kGolden;
  for (int i = 0; i < kLanes; ++i) h = Lane(h, lanes_[i]);
  for (std::size_t i = 0; i < pending_size_; ++i) h = Lane(h, pending_[i]);
  return Avalanche(h);
}

std::uint64_t Checksum64(const void* data, std::size_t size) {
  ChecksumStream stream;
  stream.update(data, size);
  return stream.finish();
}

}  // namespace hgi::bow
