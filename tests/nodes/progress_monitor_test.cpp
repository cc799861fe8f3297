// nodes/progress_monitor: what the progress bar says, from reports at known times.
#include "nodes/progress_monitor.h"

#include <gtest/gtest.h>

namespace envy::nodes {
namespace {

TEST(ProgressMonitor, SaysNodeStepFractionAndTheTimeLeftOfTheStep) {
    ProgressMonitor m;
    EXPECT_FALSE(m.active());
    EXPECT_EQ(m.text(0), "");
    // The precompute at 5 %/s from t = 0.
    for (int i = 0; i <= 8; ++i) m.update({"render", "transport precompute", 0.05 * i}, double(i));
    EXPECT_TRUE(m.active());
    EXPECT_NEAR(m.fraction(), 0.40, 1e-12);
    EXPECT_NEAR(*m.secondsLeft(8.0), 12.0, 1e-9);
    EXPECT_EQ(m.text(8.0), "render: transport precompute — 40%, about 12 s left");
    // The next step (same node, another name) is estimated from its own reports only.
    m.update({"render", "wavelet compression", 0.0}, 20.0);
    EXPECT_FALSE(m.secondsLeft(20.0).has_value());
    EXPECT_EQ(m.text(20.0), "render: wavelet compression — 0%, estimating time left");
    m.update({"render", "wavelet compression", 0.5}, 21.0);
    EXPECT_NEAR(*m.secondsLeft(21.0), 1.0, 1e-9);
    // An unnamed step of another node.
    m.update({"blur", "", 0.25}, 22.0);
    EXPECT_EQ(m.text(22.0), "blur — 25%, estimating time left");
    m.reset();
    EXPECT_FALSE(m.active());
}

}  // namespace
}  // namespace envy::nodes
