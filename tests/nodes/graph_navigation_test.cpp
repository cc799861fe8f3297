// Node-editor geometry (nodes/graph_navigation.h): framing shows every node, the wheel's
// zoom is a clamped geometric step, and wires are routed clear of the nodes between their
// ends with horizontal tangents at the ports.
#include "nodes/graph_navigation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace envy::nodes {
namespace {

/// Where scene point \p p lands in the viewport under framing \p f.
glm::dvec2 onScreen(const Framing& f, glm::dvec2 viewSize, glm::dvec2 p) { return (p - f.center) * f.zoom + viewSize * 0.5; }

TEST(GraphNavigation, FramingShowsEveryBoxInsideTheMargin) {
    // The demo's shape: one long row of nodes.
    std::vector<Box> row;
    for (int i = 0; i < 17; ++i) row.push_back({{180.0 * i, 0}, {180.0 * i + 150, 72}});
    const glm::dvec2 view(800, 400);
    const Framing f = frameBoxes(row, view, 40);
    EXPECT_LT(f.zoom, 1.0);
    for (const Box& b : row)
        for (glm::dvec2 p : {b.min, b.max}) {
            const glm::dvec2 s = onScreen(f, view, p);
            EXPECT_GE(s.x, 40 - 1e-9);
            EXPECT_LE(s.x, 760 + 1e-9);
            EXPECT_GE(s.y, 40 - 1e-9);
            EXPECT_LE(s.y, 360 + 1e-9);
        }
    // The row is as wide as the room: it fills it (not a needlessly small graph).
    EXPECT_NEAR((row.back().max.x - row.front().min.x) * f.zoom, 720, 1e-6);
}

TEST(GraphNavigation, FramingAFewNodesDoesNotMagnifyThem) {
    const Framing f = frameBoxes({{{100, 100}, {250, 172}}}, {800, 400});
    EXPECT_EQ(f.zoom, 1.0);
    EXPECT_EQ(f.center, glm::dvec2(175, 136));
    EXPECT_EQ(frameBoxes({}, {800, 400}).zoom, 1.0);
}

TEST(GraphNavigation, WheelZoomStepsAndClamps) {
    EXPECT_NEAR(zoomAfterWheel(1.0, 120), 1.2, 1e-12);
    EXPECT_NEAR(zoomAfterWheel(zoomAfterWheel(1.0, 120), -120), 1.0, 1e-12);
    EXPECT_NEAR(zoomAfterWheel(1.0, 60), std::sqrt(1.2), 1e-12);  // a touchpad's half notch
    EXPECT_EQ(zoomAfterWheel(1.9, 1200), kMaxZoom);
    EXPECT_EQ(zoomAfterWheel(0.11, -1200), kMinZoom);
}

void expectPortTangents(const std::vector<Cubic>& w, glm::dvec2 from, glm::dvec2 to) {
    ASSERT_FALSE(w.empty());
    EXPECT_EQ(w.front()[0], from);
    EXPECT_EQ(w.back()[3], to);
    EXPECT_EQ(w.front()[1].y, from.y);  // leaves the output horizontally, to the right
    EXPECT_GT(w.front()[1].x, from.x);
    EXPECT_EQ(w.back()[2].y, to.y);  // enters the input horizontally, from the left
    EXPECT_LT(w.back()[2].x, to.x);
    for (size_t i = 1; i < w.size(); ++i) EXPECT_EQ(w[i][0], w[i - 1][3]);  // one unbroken wire
}

TEST(GraphNavigation, AWireAlongARowGoesAroundTheNodesBetween) {
    // Nodes 1 and 2 of a row stand between node 0's output and node 3's input.
    const std::vector<Box> between{{{175, -5}, {335, 77}}, {{355, -5}, {515, 77}}};
    const glm::dvec2 from(150, 50), to(540, 50);
    // A straight curve at port height passes behind both (and through their ports).
    EXPECT_TRUE(wireCrosses({{from, from + glm::dvec2(100, 0), to - glm::dvec2(100, 0), to}}, between));
    const std::vector<Cubic> w = routeWire(from, to, between);
    expectPortTangents(w, from, to);
    EXPECT_FALSE(wireCrosses(w, between));
    EXPECT_GT(w.size(), 1u);
}

TEST(GraphNavigation, SpreadWiresRunInLanesOfTheirOwn) {
    const std::vector<Box> between{{{175, -5}, {335, 77}}};
    const std::vector<Cubic> a = routeWire({150, 50}, {360, 50}, between, 0), b = routeWire({150, 50}, {360, 50}, between, 6);
    ASSERT_EQ(a.size(), 3u);
    ASSERT_EQ(b.size(), 3u);
    EXPECT_FALSE(wireCrosses(b, between));
    EXPECT_NEAR(std::abs(a[1][0].y - b[1][0].y), 6, 1e-9);  // the straight parts lie 6 apart
}

TEST(GraphNavigation, AWireWithNothingInTheWayIsOneCurve) {
    const glm::dvec2 from(150, 50), to(400, 200);
    const std::vector<Cubic> w = routeWire(from, to, {{{0, 300}, {150, 372}}});
    ASSERT_EQ(w.size(), 1u);
    expectPortTangents(w, from, to);
}

TEST(GraphNavigation, RoutingTakesTheNearerFreeLane) {
    // A tall node between, and ends below its middle: the wire passes below it.
    const std::vector<Box> between{{{200, 0}, {300, 100}}};
    const glm::dvec2 from(150, 80), to(400, 80);
    const std::vector<Cubic> w = routeWire(from, to, between);
    EXPECT_FALSE(wireCrosses(w, between));
    EXPECT_GT(w[1][0].y, 100);
}

}  // namespace
}  // namespace envy::nodes
