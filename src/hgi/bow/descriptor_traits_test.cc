#include "hgi/bow/descriptor_traits.h"

#include <gtest/gtest.h>

#include <array>

namespace hgi::bow {
namespace {

TEST(DescriptorTraits, HammingDistanceCountsDifferingBits) {
  std::array<std::uint8_t, 32> a{}, b{};
  EXPECT_EQ(BinaryDescriptor256::distance(a.data(), b.data()), 0u);
  b[0] = 0xFF;
  b[31] = 0x01;
  b[17] = 0x30;
  EXPECT_EQ(BinaryDescriptor256::distance(a.data(), b.data()), 8u + 1u + 2u);
  a.fill(0xFF);
  b.fill(0x00);
  EXPECT_EQ(BinaryDescriptor256::distance(a.data(), b.data()), 256u);
}

TEST(DescriptorTraits, MajorityBitCentroidSetsBitsHeldByAtLeastHalf) {
  std::array<std::uint8_t, 32> a{}, b{}, c{}, out{};
  a[0] = 0b1100'0000;
  b[0] = 0b1000'0000;
  c[0] = 0b0100'0001;
  const std::uint8_t* three[] = {a.data(), b.data(), c.data()};
  BinaryDescriptor256::centroid(three, 3, out.data());
  EXPECT_EQ(out[0], 0b1100'0000);  // bits held by 2 of 3; the lone last bit is dropped
  const std::uint8_t* two[] = {a.data(), c.data()};
  BinaryDescriptor256::centroid(two, 2, out.data());
  EXPECT_EQ(out[0], 0b1100'0001);  // a tie (1 of 2) sets the bit, as DBoW2
}

TEST(DescriptorTraits, FloatDistanceIsSquaredL2AndCentroidTheMean) {
  std::array<float, 256> a{}, b{}, out{};
  a[0] = 1.f;
  a[255] = 2.f;
  b[255] = -1.f;
  EXPECT_FLOAT_EQ(FloatDescriptor256::distance(a.data(), b.data()), 1.f + 9.f);
  const float* members[] = {a.data(), b.data()};
  FloatDescriptor256::centroid(members, 2, out.data());
  EXPECT_FLOAT_EQ(out[0], 0.5f);
  EXPECT_FLOAT_EQ(out[255], 0.5f);
}

TEST(DescriptorTraits, ByteDistanceIsSquaredL2OnValuesAndCentroidTheRoundedMean) {
  std::array<std::uint8_t, 128> a{}, b{}, out{};
  a[3] = 255;
  b[3] = 0;
  a[127] = 10;
  b[127] = 13;
  EXPECT_EQ(ByteDescriptor128::distance(a.data(), b.data()), 255u * 255u + 9u);
  const std::uint8_t* members[] = {a.data(), b.data()};
  ByteDescriptor128::centroid(members, 2, out.data());
  EXPECT_EQ(out[3], 128);   // 127.5 rounds up
  EXPECT_EQ(out[127], 12);  // 11.5 rounds up
}

TEST(DescriptorTraits, TypeNamesRoundTrip) {
  for (DescriptorType t :
       {DescriptorType::kBinary256, DescriptorType::kFloat256, DescriptorType::kUint8x128})
    EXPECT_EQ(ParseDescriptorType(ToString(t)), t);
  EXPECT_THROW(ParseDescriptorType("surf"), std::invalid_argument);
  EXPECT_EQ(DescriptorBytes(DescriptorType::kFloat128), 512u);
  EXPECT_EQ(DescriptorBytes(DescriptorType::kFloat256), 1024u);
}

}  // namespace
}  // namespace hgi::bow
