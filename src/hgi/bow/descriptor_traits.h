#pragma once
// Descriptor traits: what the vocabulary tree needs to know about a descriptor type (its
// element type and length, its distance, whether that distance is already squared, and how to
// average a cluster). One traits class per descriptor family the project uses; descriptors
// travel as cv::Mat rows of kCvType, kLength columns, as OpenCV and our extractors return them.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include <opencv2/core.hpp>

namespace hgi::bow {

enum class DescriptorType : std::uint32_t {
  kBinary256 = 1,  ///< ORB (rBRIEF), 32 bytes, Hamming
  kFloat256 = 2,   ///< SuperPoint, 256 floats, L2
  kUint8x128 = 3,  ///< salient (SIFT-like), 128 bytes, L2 on the values
  kFloat128 = 4,   ///< SIFT, the geometric features' model-free fallback, 128 floats, L2
};
inline constexpr DescriptorType kDescriptorTypes[] = {
    DescriptorType::kBinary256, DescriptorType::kFloat256, DescriptorType::kUint8x128,
    DescriptorType::kFloat128};

/// The name used on the command line and in files: orb, superpoint, salient, sift.
std::string ToString(DescriptorType type);
/// Parses orb | superpoint | salient | sift; throws std::invalid_argument otherwise.
DescriptorType ParseDescriptorType(const std::string& name);

/// 256-bit binary descriptors (ORB): Hamming distance, majority-bit centroid (as DBoW2's FORB).
struct BinaryDescriptor256 {
  using Value = std::uint8_t;
  using Distance = std::uint32_t;
  static constexpr int kLength = 32;
  static constexpr int kCvType = CV_8U;
  static constexpr DescriptorType kType = DescriptorType::kBinary256;
  static constexpr bool kDistanceIsSquared = false;

  static Distance distance(const Value* a, const Value* b) {
    Distance bits = 0;
    for (int i = 0; i < kLength; i += 8) {
      std::uint64_t x, y;
      std::memcpy(&x, a + i, sizeof(x));
      std::memcpy(&y, b + i, sizeof(y));
      bits += static_cast<Distance>(PopCount(x ^ y));
    }
    return bits;
  }

  /// Each bit is set when at least half of the members have it set (DBoW2's FORB::meanValue).
  static void centroid(const Value* const* members, std::size_t count, Value* out) {
    // Bits are counted eight at a time: a table spreads a byte's bits over the eight byte
    // lanes of a 64-bit word, so one addition counts a whole descriptor byte. Lanes hold at
    // most 255, so the lane sums are flushed to full counters every 255 members.
    constexpr std::size_t kLaneMax = 255;
    std::size_t ones[kLength * 8] = {};
    for (std::size_t first = 0; first < count; first += kLaneMax) {
      std::uint64_t lanes[kLength] = {};
      const std::size_t last = std::min(count, first + kLaneMax);
      for (std::size_t m = first; m < last; ++m)
        for (int b = 0; b < kLength; ++b) lanes[b] += kSpreadBits[members[m][b]];
      for (int b = 0; b < kLength; ++b)
        for (int j = 0; j < 8; ++j) ones[b * 8 + j] += (lanes[b] >> (8 * j)) & 0xFF;
    }
    const std::size_t half_up = (count + 1) / 2;
    for (int b = 0; b < kLength; ++b) {
      Value byte = 0;
      for (int j = 0; j < 8; ++j)
        if (ones[b * 8 + j] >= half_up) byte = static_cast<Value>(byte | (0x80u >> j));
      out[b] = byte;
    }
  }

 private:
  // kSpreadBits[v] has bit j of v (most significant first) in byte lane j: 0 or 1 per lane.
  static constexpr std::array<std::uint64_t, 256> kSpreadBits = [] {
    std::array<std::uint64_t, 256> table{};
    for (int v = 0; v < 256; ++v)
      for (int j = 0; j < 8; ++j)
        table[std::size_t(v)] |= std::uint64_t((v >> (7 - j)) & 1) << (8 * j);
    return table;
  }();

  // Portable SWAR population count; compiles to a few instructions without -mpopcnt.
  static int PopCount(std::uint64_t x) {
    x = x - ((x >> 1) & 0x5555555555555555ULL);
    x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
    x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
    return static_cast<int>((x * 0x0101010101010101ULL) >> 56);
  }
};

/// N-d float descriptors: squared L2 distance, arithmetic-mean centroid.
template <int N, DescriptorType T>
struct FloatDescriptorL2 {
  using Value = float;
  using Distance = float;
  static constexpr int kLength = N;
  static constexpr int kCvType = CV_32F;
  static constexpr DescriptorType kType = T;
  static constexpr bool kDistanceIsSquared = true;

  static Distance distance(const Value* a, const Value* b) {
    // Independent partial sums let the compiler vectorise without -ffast-math.
    constexpr int kLanes = 8;
    float partial[kLanes] = {};
    for (int i = 0; i < kLength; i += kLanes)
      for (int j = 0; j < kLanes; ++j) {
        const float d = a[i + j] - b[i + j];
        partial[j] += d * d;
      }
    float sum = 0;
    for (float p : partial) sum += p;
    return sum;
  }

  static void centroid(const Value* const* members, std::size_t count, Value* out) {
    double sum[kLength] = {};
    for (std::size_t m = 0; m < count; ++m)
      for (int i = 0; i < kLength; ++i) sum[i] += members[m][i];
    for (int i = 0; i < kLength; ++i)
      out[i] = count ? static_cast<float>(sum[i] / double(count)) : 0.f;
  }
};

/// SuperPoint descriptors.
using FloatDescriptor256 = FloatDescriptorL2<256, DescriptorType::kFloat256>;
/// SIFT descriptors, which the geometric features use when no SuperPoint model is found.
using FloatDescriptor128 = FloatDescriptorL2<128, DescriptorType::kFloat128>;

/// 128-d uint8 descriptors (the salient SIFT-like descriptor): squared L2 distance on the byte
/// values, rounded-mean centroid.
struct ByteDescriptor128 {
  using Value = std::uint8_t;
  using Distance = std::uint32_t;
  static constexpr int kLength = 128;
  static constexpr int kCvType = CV_8U;
  static constexpr DescriptorType kType = DescriptorType::kUint8x128;
  static constexpr bool kDistanceIsSquared = true;

  static Distance distance(const Value* a, const Value* b) {
    Distance sum = 0;
    for (int i = 0; i < kLength; ++i) {
      const int d = int(a[i]) - int(b[i]);
      sum += static_cast<Distance>(d * d);
    }
    return sum;
  }

  static void centroid(const Value* const* members, std::size_t count, Value* out) {
    std::uint64_t sum[kLength] = {};
    for (std::size_t m = 0; m < count; ++m)
      for (int i = 0; i < kLength; ++i) sum[i] += members[m][i];
    for (int i = 0; i < kLength; ++i)
      out[i] = count ? static_cast<Value>((sum[i] + count / 2) / count) : Value{0};
  }
};

/// Values per descriptor (32, 256, 128, 128), whether they are floats, and the bytes one
/// descriptor of `type` occupies.
int DescriptorLength(DescriptorType type);
bool IsFloatDescriptor(DescriptorType type);
std::size_t DescriptorBytes(DescriptorType type);

}  // namespace hgi::bow
