#include "rotkit/math/series.hpp"

#include <cmath>

#include "testing.hpp"

namespace rotkit::math {
namespace {

TEST(Series, SincIsContinuousAcrossTheSeriesSwitch) {
  for (double x : {0.0, 1e-300, 1e-10, 9.999e-4, 1e-3, 1.0001e-3, 0.5, 3.0}) {
    const double want = x == 0.0 ? 1.0 : std::sin(x) / x;
    EXPECT_NEAR(sinc(x), want, 1e-16) << x;
  }
}

TEST(Series, SinRatioHasTheRightLimit) {
  EXPECT_EQ(sin_ratio(0.3, 0.0), 0.3);
  EXPECT_NEAR(sin_ratio(0.3, 1e-9), 0.3, 1e-17);
  EXPECT_NEAR(sin_ratio(0.3, 0.7), std::sin(0.21) / std::sin(0.7), 1e-16);
  EXPECT_NEAR(sin_ratio(1.0, 1.5707963267948966), 1.0, 1e-16);
}

TEST(Series, Atan2OverMatchesDirectFormula) {
  EXPECT_NEAR(atan2_over(1e-12, 1.0), 1.0, 1e-16);
  EXPECT_NEAR(atan2_over(1e-4, 2.0), std::atan2(1e-4, 2.0) / 1e-4, 1e-16);
  EXPECT_NEAR(atan2_over(1.0, -1.0), std::atan2(1.0, -1.0), 1e-16);
  EXPECT_NEAR(atan2_over(2e-3, 1.0), std::atan2(2e-3, 1.0) / 2e-3, 1e-16);
}

}  // namespace
}  // namespace rotkit::math
