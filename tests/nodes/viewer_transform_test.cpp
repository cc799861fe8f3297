// Viewer zoom and pan (nodes/viewer_transform.h) and the slots and wipe (nodes/viewer_compare.h).
#include <gtest/gtest.h>

#include <cmath>

#include "nodes/viewer_compare.h"
#include "nodes/viewer_transform.h"

namespace envy::nodes {
namespace {

void expectNear(glm::dvec2 a, glm::dvec2 b) {
    EXPECT_NEAR(a.x, b.x, 1e-9);
    EXPECT_NEAR(a.y, b.y, 1e-9);
}

TEST(ViewTransform, FitCentresTheWholeImage) {
    const ViewTransform t = ViewTransform::fit({200, 100}, {400, 400});
    EXPECT_DOUBLE_EQ(t.scale(), 2.0);
    expectNear(t.toWidget({0, 0}), {0, 100});
    expectNear(t.toWidget({200, 100}), {400, 300});
    expectNear(t.toImage(t.toWidget({37.25, 81.5})), {37.25, 81.5});
    EXPECT_EQ(ViewTransform::fit({0, 0}, {10, 10}), ViewTransform());
}

TEST(ViewTransform, OneToOneIsOnePixelPerPixelOnWholePixels) {
    const ViewTransform t = ViewTransform::oneToOne({101, 50}, {400, 301});
    EXPECT_DOUBLE_EQ(t.scale(), 1.0);
    EXPECT_EQ(t.offset().x, std::round(t.offset().x));
    EXPECT_EQ(t.offset().y, std::round(t.offset().y));
    EXPECT_NEAR(t.toWidget({50.5, 25}).x, 200, 0.5);
}

TEST(ViewTransform, ZoomKeepsThePointUnderTheCursor) {
    const ViewTransform t = ViewTransform::fit({256, 256}, {512, 300});
    for (glm::dvec2 cursor : {glm::dvec2(10, 20), glm::dvec2(300, 150), glm::dvec2(511, 299)}) {
        const glm::dvec2 under = t.toImage(cursor);
        const ViewTransform z = t.zoomedAbout(cursor, 3.0);
        EXPECT_NEAR(z.scale(), 3.0 * t.scale(), 1e-12);
        expectNear(z.toImage(cursor), under);
        expectNear(z.zoomedAbout(cursor, 1 / 3.0).toImage(cursor), under);
    }
    // Clamped to the range, still about the cursor.
    const ViewTransform big = t.zoomedAbout({100, 100}, 1e6);
    EXPECT_DOUBLE_EQ(big.scale(), ViewTransform::kMaxScale);
    expectNear(big.toImage({100, 100}), t.toImage({100, 100}));
}

TEST(ViewTransform, PanMovesEveryPointByTheDrag) {
    const ViewTransform t(2.5, {3, 4});
    expectNear(t.panned({10, -5}).toWidget({7, 8}), t.toWidget({7, 8}) + glm::dvec2(10, -5));
}

TEST(ViewTransform, FourWheelNotchesDoubleTheSize) {
    EXPECT_NEAR(std::pow(wheelZoomFactor(120), 4), 2.0, 1e-12);
    EXPECT_NEAR(wheelZoomFactor(-120) * wheelZoomFactor(120), 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(wheelZoomFactor(0), 1.0);
}

TEST(ViewerSlots, AssignRecallAndForgetRemovedNodes) {
    ViewerSlots s;
    EXPECT_EQ(s.at(1), "");
    s.assign(1, "render");
    s.assign(9, "before");
    s.assign(0, "nope");
    s.assign(10, "nope");
    EXPECT_EQ(s.at(1), "render");
    EXPECT_EQ(s.at(9), "before");
    EXPECT_EQ(s.at(0), "");
    EXPECT_EQ(s.slotOf("before"), 9);
    EXPECT_EQ(s.slotOf("nope"), 0);
    s.assign(1, "other");
    EXPECT_EQ(s.at(1), "other");
    Graph g;
    g.addNode("envy.Render", "before");
    s.forgetMissing(g.data());
    EXPECT_EQ(s.at(1), "");
    EXPECT_EQ(s.at(9), "before");
}

TEST(ViewerSlots, DigitsAssignFromTheGraphAndRecallElsewhere) {
    EXPECT_EQ(slotKeyAction(true, true), SlotKey::AssignAndShow);
    EXPECT_EQ(slotKeyAction(true, false), SlotKey::Recall);
    EXPECT_EQ(slotKeyAction(false, true), SlotKey::Recall);
}

TEST(Wipe, ALeftOfTheLineBRightOfIt) {
    Wipe w;
    w.position = 0.25;
    EXPECT_DOUBLE_EQ(w.lineX(200), 50);
    EXPECT_TRUE(w.showsA(49.5, 200));
    EXPECT_FALSE(w.showsA(50.5, 200));
    EXPECT_DOUBLE_EQ(Wipe::positionAt(150, 200), 0.75);
    EXPECT_DOUBLE_EQ(Wipe::positionAt(-5, 200), 0.0);
    EXPECT_DOUBLE_EQ(Wipe::positionAt(500, 200), 1.0);
    EXPECT_TRUE(Wipe::grabs(104, 100));
    EXPECT_FALSE(Wipe::grabs(107, 100));
}

}  // namespace
}  // namespace envy::nodes
