#include "io/core/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ulr {
namespace {

TEST(Statistics, MedianOfOddEvenAndNone) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 3.0);  // the upper middle
  EXPECT_EQ(Median({}), 0.0);
}

// Exact expectations of normal order statistics (Harter's tables): the lowest of 2 is
// -1/sqrt(pi), of 5 -1.16296, of 10 -1.53875; the 3rd lowest of 24 -1.1812 (about).
TEST(Statistics, ExpectedNormalOrderStatisticsAreWithinBlomsError) {
  EXPECT_EQ(ExpectedNormalOrderStatistic(1, 1), 0.0);
  EXPECT_NEAR(ExpectedNormalOrderStatistic(1, 2), -1.0 / std::sqrt(M_PI), 0.03);
  EXPECT_NEAR(ExpectedNormalOrderStatistic(1, 5), -1.16296, 0.03);
  EXPECT_NEAR(ExpectedNormalOrderStatistic(1, 10), -1.53875, 0.03);
  EXPECT_NEAR(ExpectedNormalOrderStatistic(3, 5), 0.0, 1e-12);  // the median of an odd count
  for (int n = 1; n <= 200; n += 7)
    for (int k = 1; k <= n; ++k) {
      const double low = ExpectedNormalOrderStatistic(k, n);
      ASSERT_TRUE(std::isfinite(low)) << k << " of " << n;
      EXPECT_NEAR(low, -ExpectedNormalOrderStatistic(n + 1 - k, n), 1e-9) << "symmetric";
      if (k > 1) {
        EXPECT_GT(low, ExpectedNormalOrderStatistic(k - 1, n));
      }
    }
  // Outside [1, n], or no draws: no statistic, and no NaN.
  EXPECT_EQ(ExpectedNormalOrderStatistic(0, 5), 0.0);
  EXPECT_EQ(ExpectedNormalOrderStatistic(6, 5), 0.0);
  EXPECT_EQ(ExpectedNormalOrderStatistic(1, 0), 0.0);
  EXPECT_EQ(ExpectedNormalOrderStatistic(1, -3), 0.0);
}

}  // namespace
}  // namespace ulr
