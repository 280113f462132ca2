// prediction::LagEstimate: the median of the newest measurements of the robot's lag.
#include "contourd/prediction/lag_estimate.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace contourd::prediction {
namespace {

TEST(LagEstimate, IsTheMedianOfTheNewestFive) {
  LagEstimate e;
  EXPECT_FALSE(e.known());
  EXPECT_DOUBLE_EQ(e.lag_s(), 0.0);
  EXPECT_TRUE(e.add(0.70));
  EXPECT_TRUE(e.known());  // one measurement is a lag (the first after a start is short)
  EXPECT_DOUBLE_EQ(e.lag_s(), 0.70);
  EXPECT_TRUE(e.add(0.90));
  EXPECT_DOUBLE_EQ(e.lag_s(), 0.80);  // even count: the mean of the middle two
  for (const double l : {0.60, 0.80}) EXPECT_TRUE(e.add(l));
  EXPECT_DOUBLE_EQ(e.lag_s(), 0.75);
  EXPECT_TRUE(e.add(3.0));  // a stray one does not move the median far
  EXPECT_DOUBLE_EQ(e.lag_s(), 0.80);
}

TEST(LagEstimate, FollowsTheNewestFive) {
  LagEstimate e;
  for (int k = 0; k < 5; ++k) e.add(0.5);
  EXPECT_DOUBLE_EQ(e.lag_s(), 0.5);
  for (int k = 0; k < 2; ++k) e.add(0.9);
  EXPECT_DOUBLE_EQ(e.lag_s(), 0.5);  // 3 of 5 still 0.5
  e.add(0.9);
  EXPECT_DOUBLE_EQ(e.lag_s(), 0.9);  // now 3 of 5 are 0.9
  EXPECT_EQ(e.count(), LagEstimate::window);
  e.clear();
  EXPECT_FALSE(e.known());
}

TEST(LagEstimate, RefusesNegativeTooLongAndNonFiniteLags) {
  LagEstimate e;
  EXPECT_FALSE(e.add(-0.01));
  EXPECT_FALSE(e.add(LagEstimate::max_lag_s + 0.01));
  EXPECT_FALSE(e.add(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(e.add(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(e.count(), 0u);
  EXPECT_TRUE(e.add(0.0));
  EXPECT_TRUE(e.add(LagEstimate::max_lag_s));
}

}  // namespace
}  // namespace contourd::prediction
