#include "binn/lattice/statistics.hpp"

#include <gtest/gtest.h>

namespace binn::lattice {
namespace {

// The one percentile of every report: linear between the closest ranks (numpy's default).
TEST(Statistics, PercentileInterpolatesBetweenTheClosestRanks) {
  const std::vector<double> v{4, 1, 3, 2};  // sorted: 1 2 3 4
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile(v, 0.99), 3.97);  // position 2.97
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile({7}, 0.99), 7.0);
  EXPECT_DOUBLE_EQ(percentile({}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(percentile(v, 2.0), 4.0);  // clamped to the maximum
}

}  // namespace
}  // namespace binn::lattice
