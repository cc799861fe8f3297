// Keyframe curves of scene files against closed forms: step, linear, smooth (smoothstep for
// two keys, Catmull-Rom Hermite through interior keys), held values outside the keys.
#include "core/scene/keyframes.h"

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace envy {
namespace {

VecCurve curve(std::vector<VecKey> keys) { return VecCurve(std::move(keys)); }

double smoothstep(double s) { return s * s * (3 - 2 * s); }

TEST(Keyframes, LinearIsExactAtKeysAndStraightBetween) {
    const glm::dvec3 a(1, -2, 10), b(5, 2, -30);
    const VecCurve c = curve({{1, a, KeyInterp::Linear}, {5, b, KeyInterp::Linear}});
    EXPECT_EQ(c.at(1), a);
    EXPECT_EQ(c.at(5), b);
    for (int f = 1; f <= 5; ++f) {
        const double s = (f - 1) / 4.0;
        for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(c.at(f)[i], a[i] + s * (b[i] - a[i])) << f;
    }
    EXPECT_DOUBLE_EQ(c.at(2.5).x, 1 + 1.5);  // sub-frames interpolate too
}

TEST(Keyframes, ValuesHoldBeforeTheFirstAndAfterTheLastKey) {
    const glm::dvec3 a(1, 2, 3), b(4, 5, 6);
    for (KeyInterp interp : {KeyInterp::Linear, KeyInterp::Smooth, KeyInterp::Step}) {
        const VecCurve c = curve({{10, a, interp}, {20, b, interp}});
        EXPECT_EQ(c.at(9), a);
        EXPECT_EQ(c.at(-1000000), a);
        EXPECT_EQ(c.at(21), b);
        EXPECT_EQ(c.at(1e8), b);
    }
    // One key: that value everywhere.
    const VecCurve one = curve({{3, a}});
    EXPECT_EQ(one.at(-5), a);
    EXPECT_EQ(one.at(3), a);
    EXPECT_EQ(one.at(99), a);
}

TEST(Keyframes, StepHoldsEachKeyUntilTheNext) {
    const VecCurve c = curve({{1, glm::dvec3(1), KeyInterp::Step},
                              {4, glm::dvec3(2), KeyInterp::Step},
                              {6, glm::dvec3(3), KeyInterp::Step}});
    const double expected[] = {1, 1, 1, 2, 2, 3, 3};
    for (int f = 1; f <= 7; ++f) EXPECT_EQ(c.at(f).x, expected[f - 1]) << f;
    EXPECT_EQ(c.at(3.999).y, 1.0);
}

TEST(Keyframes, SmoothBetweenTwoKeysIsSmoothstep) {
    const glm::dvec3 a(0, 10, -4), b(8, 10, 4);
    const VecCurve c = curve({{0, a, KeyInterp::Smooth}, {8, b, KeyInterp::Smooth}});
    for (int f = 0; f <= 8; ++f) {
        const double s = smoothstep(f / 8.0);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.at(f)[i], a[i] + s * (b[i] - a[i]), 1e-12) << f;
    }
    // Eases: zero slope at both ends, steepest (1.5× the linear slope) in the middle.
    const double h = 1e-4, linear = (b.x - a.x) / 8.0;
    EXPECT_NEAR((c.at(h) - c.at(0)).x / h, 0.0, 1e-3);
    EXPECT_NEAR((c.at(8) - c.at(8 - h)).x / h, 0.0, 1e-3);
    EXPECT_NEAR((c.at(4 + h) - c.at(4 - h)).x / (2 * h), 1.5 * linear, 1e-6);
}

TEST(Keyframes, SmoothThroughInteriorKeysIsCatmullRomHermite) {
    // Keys 0 → 4 → 10 at frames 0, 10, 20: the tangent at frame 10 is (10 − 0)/20 = 0.5 per
    // frame, zero at the ends. Midway through the first segment (s = ½, dt = 10) the Hermite
    // basis is h00 = h01 = ½, h10 = ⅛, h11 = −⅛: ½·0 + ⅛·10·0 + ½·4 − ⅛·10·0.5 = 1.375; midway
    // through the second, ½·4 + ⅛·10·0.5 + ½·10 − ⅛·10·0 = 7.625.
    const VecCurve c = curve({{0, glm::dvec3(0), KeyInterp::Smooth},
                              {10, glm::dvec3(4), KeyInterp::Smooth},
                              {20, glm::dvec3(10), KeyInterp::Smooth}});
    EXPECT_NEAR(c.at(5).x, 1.375, 1e-12);
    EXPECT_NEAR(c.at(15).x, 7.625, 1e-12);
    EXPECT_EQ(c.at(10).x, 4.0);
    // C¹ through the interior key: both one-sided slopes are the Catmull-Rom tangent.
    const double h = 1e-5;
    EXPECT_NEAR((c.at(10) - c.at(10 - h)).x / h, 0.5, 1e-4);
    EXPECT_NEAR((c.at(10 + h) - c.at(10)).x / h, 0.5, 1e-4);
}

TEST(Keyframes, EachKeyChoosesHowItGoesToTheNext) {
    // step, then linear, then smooth (the last key's interp is never used).
    const VecCurve c = curve({{0, glm::dvec3(0), KeyInterp::Step},
                              {2, glm::dvec3(10), KeyInterp::Linear},
                              {6, glm::dvec3(20), KeyInterp::Smooth},
                              {10, glm::dvec3(20), KeyInterp::Linear}});
    EXPECT_EQ(c.at(1).x, 0.0);
    EXPECT_EQ(c.at(2).x, 10.0);
    EXPECT_DOUBLE_EQ(c.at(3).x, 12.5);
    // Smooth from (6, 20) to (10, 20): tangent at 6 is (20 − 10)/(10 − 2) = 1.25, at the end 0.
    // s = ½: ½·20 + ⅛·4·1.25 + ½·20 − 0 = 20.625 (the spline overshoots the flat keys).
    EXPECT_NEAR(c.at(8).x, 20.625, 1e-12);
}

TEST(Keyframes, ConstantCurvesAndOrderChecks) {
    EXPECT_TRUE(curve({{1, glm::dvec3(2)}, {9, glm::dvec3(2)}}).isConstant());
    EXPECT_FALSE(curve({{1, glm::dvec3(2)}, {9, glm::dvec3(2, 2, 2.5)}}).isConstant());
    AnimatedVec v;
    v.constant = glm::dvec3(7);
    EXPECT_FALSE(v.animated());
    EXPECT_EQ(v.at(123), glm::dvec3(7));
    v.curve = curve({{1, glm::dvec3(0)}, {2, glm::dvec3(1)}});
    EXPECT_TRUE(v.animated());
    EXPECT_EQ(v.at(2), glm::dvec3(1));

    try {
        curve({{2, glm::dvec3(0)}, {1, glm::dvec3(1)}});
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "keys must be in increasing frame order (frame 1 after frame 2)");
    }
    EXPECT_THROW(curve({{2, glm::dvec3(0)}, {2, glm::dvec3(1)}}), Error);
    EXPECT_THROW(curve({}), Error);
}

TEST(Keyframes, InterpolationNames) {
    for (KeyInterp i : {KeyInterp::Linear, KeyInterp::Smooth, KeyInterp::Step})
        EXPECT_EQ(parseKeyInterp(keyInterpName(i)), i);
    EXPECT_FALSE(parseKeyInterp("bezier"));
    EXPECT_FALSE(parseKeyInterp("Linear"));
}

}  // namespace
}  // namespace envy
