// The default pane sizes of envylight-gui's window (nodes/gui_layout.h).
#include <gtest/gtest.h>

#include "nodes/gui_layout.h"

namespace envy::nodes {
namespace {

TEST(DefaultPaneSizes, ShareTheAreaExactly) {
    for (int w : {300, 640, 1280, 1600, 2560, 3840})
        for (int h : {200, 480, 860, 1000, 2160}) {
            const PaneSizes s = defaultPaneSizes(w, h);
            EXPECT_EQ(s.leftWidth + s.paramsWidth, w) << w << "x" << h;
            EXPECT_EQ(s.viewerHeight + s.graphHeight, h) << w << "x" << h;
            EXPECT_GT(s.paramsWidth, 0);
            EXPECT_GT(s.graphHeight, 0);
        }
}

TEST(DefaultPaneSizes, AtTheDefaultWindowTheGraphIsNoStrip) {
    // The window of the issue: 1280×860 gave the node graph 70 px.
    const PaneSizes s = defaultPaneSizes(1280, 760);
    EXPECT_EQ(s.graphHeight, int(760 * 0.38));
    EXPECT_EQ(s.viewerHeight, 760 - int(760 * 0.38));
    EXPECT_EQ(s.paramsWidth, 320);  // a quarter is 320
    const PaneSizes big = defaultPaneSizes(1600, 900);
    EXPECT_EQ(big.paramsWidth, 400);
    EXPECT_EQ(big.graphHeight, 342);
}

TEST(DefaultPaneSizes, ClampedToTheirBounds) {
    EXPECT_EQ(defaultPaneSizes(3840, 2000).paramsWidth, 480);  // a quarter would be 960
    EXPECT_EQ(defaultPaneSizes(1000, 2000).paramsWidth, 320);  // a quarter would be 250
    EXPECT_EQ(defaultPaneSizes(1000, 500).graphHeight, 220);   // 38% would be 190
}

TEST(DefaultPaneSizes, NoPaneBelowItsMinimumWhileTheAreaAllowsIt) {
    for (int w = PaneMinimums::kParamsWidth + PaneMinimums::kViewerWidth; w < 1200; w += 37)
        for (int h = PaneMinimums::kGraphHeight + PaneMinimums::kViewerHeight; h < 900; h += 29) {
            const PaneSizes s = defaultPaneSizes(w, h);
            EXPECT_GE(s.paramsWidth, PaneMinimums::kParamsWidth) << w << "x" << h;
            EXPECT_GE(s.leftWidth, PaneMinimums::kViewerWidth) << w << "x" << h;
            EXPECT_GE(s.graphHeight, PaneMinimums::kGraphHeight) << w << "x" << h;
            EXPECT_GE(s.viewerHeight, PaneMinimums::kViewerHeight) << w << "x" << h;
        }
    // Too small for the minimums: shared in their proportion, nothing negative.
    const PaneSizes tiny = defaultPaneSizes(260, 160);
    EXPECT_EQ(tiny.paramsWidth, int(260.0 * 280 / 520));
    EXPECT_EQ(tiny.graphHeight, 80);
}

}  // namespace
}  // namespace envy::nodes
