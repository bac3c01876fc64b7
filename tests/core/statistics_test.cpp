#include "core/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace vfsd {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Statistics, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(*median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(*median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(*median({7.0}), 7.0);
}

TEST(Statistics, NonFiniteValuesAreDropped) {
  EXPECT_DOUBLE_EQ(*median({kNaN, 1.0, 3.0, kInf, -kInf}), 2.0);
  EXPECT_FALSE(median({kNaN, kInf}).has_value());
  EXPECT_FALSE(median({}).has_value());
  EXPECT_FALSE(percentile({}, 0.9).has_value());
}

// Type 7: rank q·(n−1), linear between neighbours; the values below are numpy.percentile's.
TEST(Statistics, PercentileInterpolatesLinearlyBetweenOrderStatistics) {
  const std::vector<double> v = {10.0, 0.0, 30.0, 20.0, 40.0};
  EXPECT_DOUBLE_EQ(*percentile(v, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(*percentile(v, 1.0), 40.0);
  EXPECT_DOUBLE_EQ(*percentile(v, 0.25), 10.0);
  EXPECT_DOUBLE_EQ(*percentile(v, 0.95), 38.0);
  EXPECT_DOUBLE_EQ(*percentile(v, 0.1), 4.0);
  EXPECT_DOUBLE_EQ(*percentile({1.0, 2.0}, 0.5), 1.5);
}

TEST(Statistics, PercentileClampsTheLevel) {
  const std::vector<double> v = {1.0, 2.0, 3.0};
  EXPECT_DOUBLE_EQ(*percentile(v, -1.0), 1.0);
  EXPECT_DOUBLE_EQ(*percentile(v, 2.0), 3.0);
}

TEST(Statistics, RepeatedValues) {
  EXPECT_DOUBLE_EQ(*percentile({5.0, 5.0, 5.0, 1.0}, 0.5), 5.0);
  EXPECT_DOUBLE_EQ(*percentile({5.0, 5.0, 5.0, 1.0}, 0.0), 1.0);
}

}  // namespace
}  // namespace vfsd
