#pragma once
// The fixed 64-byte header of the binary vocabulary format (layout in vocabulary_io.h);
// internal to the bow module.

#include <cstdint>
#include <string>

#include "hgi/bow/descriptor_traits.h"

namespace hgi::bow {

inline constexpr char kBinaryMagic[8] = {'H', 'G', 'I', 'V', 'O', 'C', 'A', 'B'};
inline constexpr std::uint32_t kBinaryVersion = 1;
inline constexpr std::size_t kBinaryHeaderBytes = 64;
inline constexpr std::uint32_t kMaxDescriptionBytes = 64 * 1024;

struct BinaryHeader {
  std::uint32_t version = kBinaryVersion;
  DescriptorType type = DescriptorType::kBinary256;
  std::uint32_t descriptor_bytes = 0;
  std::uint32_t branching = 0;
  std::uint32_t depth = 0;
  std::uint32_t weighting = 0;
  std::uint32_t scoring = 0;
  std::uint32_t description_bytes = 0;
  std::uint64_t nodes = 0;
  std::uint64_t words = 0;

  std::string Encode() const;
  /// Checks magic, version and field ranges of the first kBinaryHeaderBytes of a file of
  /// `file_size` bytes; throws InputError naming `path`.
  static BinaryHeader Decode(const std::string& head, std::uint64_t file_size,
                             const std::string& path);
  /// Size of the whole file this header describes, checksum included.
  std::uint64_t fileBytes() const;
};

}  // namespace hgi::bow
