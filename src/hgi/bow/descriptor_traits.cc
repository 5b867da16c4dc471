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
  }
  return "unknown";
}

DescriptorType ParseDescriptorType(const std::string& name) {
  for (DescriptorType t :
       {DescriptorType::kBinary256, DescriptorType::kFloat256, DescriptorType::kUint8x128})
    if (ToString(t) == name) return t;
  throw std::invalid_argument("unknown descriptor type '" + name + "' (orb, superpoint, salient)");
}

std::size_t DescriptorBytes(DescriptorType type) {
  switch (type) {
    case DescriptorType::kBinary256:
      return sizeof(BinaryDescriptor256::Value) * BinaryDescriptor256::kLength;
    case DescriptorType::kFloat256:
      return sizeof(FloatDescriptor256::Value) * FloatDescriptor256::kLength;
    case DescriptorType::kUint8x128:
      return sizeof(ByteDescriptor128::Value) * ByteDescriptor128::kLength;
  }
  return 0;
}

}  // namespace hgi::bow
