// The one range check of frames (core/util/frames.h) that graph files, scene keyframes and
// the CLI share: frames beyond ±10⁸ are refused, so no frame loop can overflow (issue 12:
// --frame 2147483647 wrapped to negative frames and ran until the disk was full).
#include "core/util/frames.h"

#include <gtest/gtest.h>

namespace envy {
namespace {

TEST(Frames, RangesWithinTheLimitsPass) {
    EXPECT_EQ(frameProblem(1), "");
    EXPECT_EQ(frameProblem(-kMaxFrame), "");
    EXPECT_EQ(frameProblem(kMaxFrame), "");
    EXPECT_EQ(frameRangeProblem(-3, -3), "");
    EXPECT_EQ(frameRangeProblem(-kMaxFrame, kMaxFrame), "");
}

TEST(Frames, FramesThatWouldOverflowALoopAreRefused) {
    EXPECT_EQ(frameProblem(2147483647),
              "frame 2147483647 is out of range (frames are between -100000000 and 100000000)");
    EXPECT_EQ(frameProblem(kMaxFrame + 1),
              "frame 100000001 is out of range (frames are between -100000000 and 100000000)");
    EXPECT_EQ(frameProblem(-kMaxFrame - 1),
              "frame -100000001 is out of range (frames are between -100000000 and 100000000)");
    EXPECT_EQ(frameRangeProblem(2147483646, 2147483647),
              "frame 2147483646 is out of range (frames are between -100000000 and 100000000)");
    EXPECT_EQ(frameRangeProblem(1, 2147483647),
              "frame 2147483647 is out of range (frames are between -100000000 and 100000000)");
    EXPECT_EQ(frameRangeProblem(5, 4), "the range ends (4) before it starts (5)");
}

}  // namespace
}  // namespace envy
