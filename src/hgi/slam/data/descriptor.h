#pragma once
// A 256-bit ORB descriptor held by value (map points copy it between threads).

#include <array>
#include <cstdint>
#include <cstring>

#include <opencv2/core.hpp>

#include "hgi/feature/orb_extractor.h"

namespace hgi::slam {

using Descriptor = std::array<std::uint8_t, 32>;

inline Descriptor DescriptorRow(const cv::Mat& descriptors, int row) {
  Descriptor d;
  std::memcpy(d.data(), descriptors.ptr<std::uint8_t>(row), d.size());
  return d;
}

inline int DescriptorDistance(const Descriptor& a, const std::uint8_t* b) {
  return feature::HammingDistance(a.data(), b);
}

}  // namespace hgi::slam
