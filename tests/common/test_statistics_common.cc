// common/statistics.h: the standard score the sweep studies' verdicts use.
#include "common/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using granscale::z_score;

// Errors combined in quadrature; no score where neither side has an error beyond round-off (replicas
// that agree to the last digits once gave z = 1e14) or a side is missing.
TEST(ZScore, CombinesTheErrorsAndRefusesADifferenceOverNoError)
{
  EXPECT_NEAR(z_score(1.3, 0.3, 1.0, 0.4), 0.6, 1e-12);
  EXPECT_NEAR(z_score(1.0, 0.0, 1.5, 0.1), -5.0, 1e-12);
  EXPECT_TRUE(std::isnan(z_score(1.52, 0.0, 1.5, 0.0)));
  EXPECT_TRUE(std::isnan(z_score(1.52, 2e-16, 1.5, 0.0))); // round-off, not an error
  EXPECT_NEAR(z_score(1.52, 1e-9, 1.5, 0.0), 2e7, 1e-3);  // a tiny error that is one
  EXPECT_TRUE(std::isnan(z_score(std::numeric_limits<double>::quiet_NaN(), 0.1, 1.0, 0.1)));
  EXPECT_TRUE(std::isnan(z_score(1.0, 0.1, std::numeric_limits<double>::infinity(), 0.1)));
  EXPECT_TRUE(std::isnan(z_score(0.0, 0.0, 0.0, 0.0)));
}
