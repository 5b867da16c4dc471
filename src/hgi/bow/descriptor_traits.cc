#include "hgi/bow/descriptor_traits.h"

#include <stdexcept>

namespace hgi::bow {

std::string ToString(DescriptorType type) {
  switch (type) {
    case DescriptorType::kBinary256:
      return "orb";
    case DescriptorType::kFloat256:
      return "superpoint";
    case DescriptorType::kUint8x128:
      return "salient";
    case DescriptorType::kFloat128:
      return "sift";
  }
  return "unknown";
}

DescriptorType ParseDescriptorType(const std::string& name) {
  for (DescriptorType t : kDescriptorTypes)
    if (ToString(t) == name) return t;
  throw std::invalid_argument("unknown descriptor type '" + name +
                              "' (orb, superpoint, salient, sift)");
}

int DescriptorLength(DescriptorType type) {
  switch (type) {
    case DescriptorType::kBinary256:
      return BinaryDescriptor256::kLength;
    case DescriptorType::kFloat256:
      return FloatDescriptor256::kLength;
    case DescriptorType::kUint8x128:
      return ByteDescriptor128::kLength;
    case DescriptorType::kFloat128:
      return FloatDescriptor128::kLength;
  }
  return 0;
}

bool IsFloatDescriptor(DescriptorType type) {
  return type == DescriptorType::kFloat256 || type == DescriptorType::kFloat128;
}

std::size_t DescriptorBytes(DescriptorType type) {
  return std::size_t(DescriptorLength(type)) * (IsFloatDescriptor(type) ? sizeof(float) : 1);
}

}  // namespace hgi::bow
