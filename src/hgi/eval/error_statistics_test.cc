#include "hgi/eval/error_statistics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hgi::eval {
namespace {

TEST(ErrorStatistics, MatchesHandComputedValues) {
  // errors 1, 2, 3, 4: mean 2.5, sse 30, rmse sqrt(7.5), population std sqrt(1.25).
  const ErrorStatistics s = ComputeStatistics({3, 1, 4, 2});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
}

TEST(ErrorStatistics, OddCountMedianIsTheMiddleValue) {
  EXPECT_DOUBLE_EQ(ComputeStatistics({5, 1, 9}).median, 5.0);
}

TEST(ErrorStatistics, EmptyInputGivesZeros) {
  const ErrorStatistics s = ComputeStatistics({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.rmse, 0.0);
}

}  // namespace
}  // namespace hgi::eval
