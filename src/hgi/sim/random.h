#pragma once
// Deterministic randomness for the simulator. Every stream is a std::mt19937 seeded from the
// user's seed mixed with the identity of what it generates (a building, a frame, a texture),
// so an object looks the same whichever order or thread produces it. The distributions are
// written out here because the standard library's are not guaranteed to agree across
// implementations, and byte-identical renders must not depend on that.

#include <cmath>
#include <cstdint>
#include <random>

namespace hgi::sim {

/// SplitMix64 finaliser: a fast, well-mixed hash of a 64-bit value.
inline std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// A seed for one object: the user's seed, a domain tag (what kind of object) and its index.
inline std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t domain, std::uint64_t index = 0) {
  return Mix64(Mix64(seed ^ Mix64(domain)) + index);
}

/// Hash of (seed, a, b) mapped to [0, 1): per-pixel noise without a sequential generator.
inline float HashUnit(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  const std::uint64_t h = Mix64(seed ^ Mix64(a * 0x100000001b3ULL + b));
  return static_cast<float>(h >> 40) * (1.0f / 16777216.0f);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(static_cast<std::mt19937::result_type>(Mix64(seed))) {}

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 8) * (1.0 / 16777216.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] inclusive.
  int integer(int lo, int hi) {
    const auto span = static_cast<std::uint32_t>(hi - lo + 1);
    return lo + static_cast<int>(engine_() % span);
  }
  bool chance(double probability) { return uniform() < probability; }
  /// Standard normal by Box-Muller.
  double normal() {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  std::uint64_t next64() { return (static_cast<std::uint64_t>(engine_()) << 32) | engine_(); }

 private:
  std::mt19937 engine_;
};

}  // namespace hgi::sim
