// core/util/progress: the time-left estimate against closed forms (a step at a constant
// rate, a step that restarts) and its wording.
#include <gtest/gtest.h>

#include "core/util/progress.h"

namespace envy {
namespace {

TEST(EtaEstimator, AConstantRateGivesTheExactTimeLeftAndCountsDownBetweenReports) {
    // 2 % per second from t = 10 s: at 40 % (t = 30 s) 30 s are left.
    EtaEstimator eta;
    for (int i = 0; i <= 20; ++i) eta.update(0.02 * i, 10.0 + i);
    ASSERT_TRUE(eta.secondsLeft(30.0).has_value());
    EXPECT_NEAR(*eta.secondsLeft(30.0), 30.0, 1e-9);
    // No report for 4 s: the estimate counts down, not up.
    EXPECT_NEAR(*eta.secondsLeft(34.0), 26.0, 1e-9);
    EXPECT_DOUBLE_EQ(*eta.secondsLeft(100.0), 0.0);
}

TEST(EtaEstimator, SaysNothingUntilEnoughIsKnownAndZeroWhenDone) {
    EtaEstimator eta;
    EXPECT_FALSE(eta.secondsLeft(0).has_value());
    eta.update(0.0, 0.0);
    eta.update(0.005, 0.2);  // under 1 % and under half a second
    EXPECT_FALSE(eta.secondsLeft(0.2).has_value());
    eta.update(0.05, 0.4);  // 5 % but only 0.4 s
    EXPECT_FALSE(eta.secondsLeft(0.4).has_value());
    eta.update(0.10, 1.0);  // 10 % in 1 s: 9 s left
    EXPECT_NEAR(*eta.secondsLeft(1.0), 9.0, 1e-9);
    eta.update(1.0, 3.0);
    EXPECT_DOUBLE_EQ(*eta.secondsLeft(3.0), 0.0);
}

TEST(EtaEstimator, AFractionGoingBackStartsTheStepOver) {
    // A first step runs slowly (1 %/s); the next one starts at 0 and runs at 10 %/s: its
    // estimate must come from its own rate only.
    EtaEstimator eta;
    for (int i = 0; i <= 50; ++i) eta.update(0.01 * i, i);
    EXPECT_NEAR(*eta.secondsLeft(50), 50.0, 1e-9);
    eta.update(0.0, 100.0);
    EXPECT_FALSE(eta.secondsLeft(100.0).has_value());
    eta.update(0.2, 102.0);
    EXPECT_NEAR(*eta.secondsLeft(102.0), 8.0, 1e-9);
    eta.reset();
    EXPECT_FALSE(eta.secondsLeft(102.0).has_value());
}

TEST(FormatTimeLeft, RoundsToSecondsAndUsesMinutesAndHours) {
    EXPECT_EQ(formatTimeLeft(0.3), "almost done");
    EXPECT_EQ(formatTimeLeft(41.6), "about 42 s left");
    EXPECT_EQ(formatTimeLeft(190), "about 3 min 10 s left");
    EXPECT_EQ(formatTimeLeft(2 * 3600 + 5 * 60 + 30), "about 2 h 5 min left");
}

}  // namespace
}  // namespace envy
