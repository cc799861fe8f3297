// Keyframe interpolation against closed forms (§3.3), value checks, and parameter tracks.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "nodes/node_type.h"
#include "nodes/param.h"

namespace envy::nodes {
namespace {

ParamSpec floatSpec(double lo = -1e9, double hi = 1e9) {
    ParamSpec s;
    s.name = "x";
    s.type = ParamType::Float;
    s.defaultValue = 0.0;
    s.min = lo;
    s.max = hi;
    return s;
}

ParamSpec specOf(ParamType t, ParamValue def) {
    ParamSpec s;
    s.name = "x";
    s.type = t;
    s.defaultValue = std::move(def);
    return s;
}

double at(const ParamSpec& s, const Param& p, double f) { return std::get<double>(sampleParam(s, p, f)); }

TEST(Keyframes, ConstantIsItsValueEverywhere) {
    const ParamSpec s = floatSpec();
    const Param p(0.75);
    EXPECT_EQ(at(s, p, -100), 0.75);
    EXPECT_EQ(at(s, p, 7), 0.75);
}

TEST(Keyframes, LinearIsTheChord) {
    const ParamSpec s = floatSpec();
    const Param p = Param::animated({{0, 1.0, Interp::Linear}, {10, 6.0, Interp::Linear}});
    for (double f = 0; f <= 10; f += 0.5) EXPECT_NEAR(at(s, p, f), 1.0 + 0.5 * f, 1e-12) << f;
    // Outside the keys the end values hold.
    EXPECT_EQ(at(s, p, -5), 1.0);
    EXPECT_EQ(at(s, p, 25), 6.0);
}

TEST(Keyframes, StepHoldsUntilTheNextKey) {
    const ParamSpec s = floatSpec();
    const Param p = Param::animated({{0, 1.0, Interp::Step}, {10, 6.0, Interp::Linear}, {20, 0.0, Interp::Linear}});
    EXPECT_EQ(at(s, p, 0), 1.0);
    EXPECT_EQ(at(s, p, 9.99), 1.0);
    EXPECT_EQ(at(s, p, 10), 6.0);
    EXPECT_NEAR(at(s, p, 15), 3.0, 1e-12);  // the second segment is linear
}

TEST(Keyframes, SmoothBetweenTwoKeysIsSmoothstepInTime) {
    const ParamSpec s = floatSpec();
    const Param p = Param::animated({{0, 2.0, Interp::Smooth}, {8, 10.0, Interp::Linear}});
    for (double f = 0; f <= 8; f += 1) {
        const double u = f / 8;
        EXPECT_NEAR(at(s, p, f), 2.0 + 8.0 * (3 * u * u - 2 * u * u * u), 1e-12) << f;
    }
}

TEST(Keyframes, SmoothUsesCatmullRomTangentsAtInteriorKeys) {
    // Keys (0, 0), (10, 10), (20, 30): tangent at the middle key (30 − 0)/(20 − 0) = 1.5 per
    // frame, 0 at the ends. Cubic Hermite: h00 v0 + h10 Δt m0 + h01 v1 + h11 Δt m1.
    const ParamSpec s = floatSpec();
    const Param p = Param::animated({{0, 0.0, Interp::Smooth}, {10, 10.0, Interp::Smooth}, {20, 30.0, Interp::Smooth}});
    auto hermite = [](double u, double dt, double v0, double m0, double v1, double m1) {
        return (2 * u * u * u - 3 * u * u + 1) * v0 + (u * u * u - 2 * u * u + u) * dt * m0 + (-2 * u * u * u + 3 * u * u) * v1 +
               (u * u * u - u * u) * dt * m1;
    };
    for (double f = 0; f <= 20; f += 0.5) {
        const double want = f < 10 ? hermite(f / 10, 10, 0, 0, 10, 1.5) : hermite((f - 10) / 10, 10, 10, 1.5, 30, 0);
        EXPECT_NEAR(at(s, p, f), want, 1e-12) << f;
    }
    EXPECT_NEAR(at(s, p, 5), 3.125, 1e-12);  // by hand: 0.5·10 − 0.125·10·1.5
    // C1 at the interior key: one-sided slopes agree with the tangent.
    const double h = 1e-4;
    EXPECT_NEAR((at(s, p, 10) - at(s, p, 10 - h)) / h, 1.5, 1e-3);
    EXPECT_NEAR((at(s, p, 10 + h) - at(s, p, 10)) / h, 1.5, 1e-3);
}

TEST(Keyframes, InterpolatedValuesAreClampedToTheRange) {
    // Keys (0, 0), (10, 0.9), (20, 1): the tangent at the middle key, 0.05 per frame, carries the
    // spline past 1 in the second segment (1.0125 at frame 15, by hand); the range is [0, 1].
    const ParamSpec s = floatSpec(0.0, 1.0);
    const Param p = Param::animated({{0, 0.0, Interp::Smooth}, {10, 0.9, Interp::Smooth}, {20, 1.0, Interp::Smooth}});
    EXPECT_EQ(at(s, p, 15), 1.0);
    const ParamSpec wide = floatSpec();
    EXPECT_NEAR(at(wide, p, 15), 1.0125, 1e-12);
    for (double f = 0; f <= 20; f += 0.25) {
        EXPECT_GE(at(s, p, f), 0.0) << f;
        EXPECT_LE(at(s, p, f), 1.0) << f;
    }
}

TEST(Keyframes, IntsInterpolateAndRound) {
    ParamSpec s = specOf(ParamType::Int, 0);
    s.min = 0;
    s.max = 100;
    const Param p = Param::animated({{0, 0, Interp::Linear}, {10, 5, Interp::Linear}});
    EXPECT_EQ(std::get<int>(sampleParam(s, p, 3)), 2);  // 1.5 rounds away from zero
    EXPECT_EQ(std::get<int>(sampleParam(s, p, 4)), 2);
    EXPECT_EQ(std::get<int>(sampleParam(s, p, 9)), 5);  // 4.5
}

TEST(Keyframes, ColoursInterpolatePerChannel) {
    ParamSpec s = specOf(ParamType::Color, glm::dvec3(1.0));
    s.min = 0;
    s.max = 100;
    const Param p = Param::animated({{0, glm::dvec3(0, 1, 2), Interp::Linear}, {4, glm::dvec3(4, 1, 0), Interp::Linear}});
    const glm::dvec3 c = std::get<glm::dvec3>(sampleParam(s, p, 1));
    EXPECT_NEAR(c.x, 1.0, 1e-12);
    EXPECT_NEAR(c.y, 1.0, 1e-12);
    EXPECT_NEAR(c.z, 1.5, 1e-12);
}

double angleBetween(const glm::dquat& a, const glm::dquat& b) {
    return 2 * std::acos(std::min(1.0, std::abs(glm::dot(glm::normalize(a), glm::normalize(b)))));
}

TEST(Rotation, EulerDegreesOfEitherForm) {
    EXPECT_EQ(Rotation::euler({10, 20, 30}).eulerDegrees(), glm::dvec3(10, 20, 30));
    // A quaternion form: 90° about Y, and one made from Euler angles, read back as those.
    const glm::dvec3 y90 = Rotation::quaternion(glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 1, 0))).eulerDegrees();
    EXPECT_NEAR(glm::distance(y90, glm::dvec3(0, 90, 0)), 0, 1e-3);
    const glm::dvec3 a(-35, 40, 120);
    const glm::dvec3 back = Rotation::quaternion(Rotation::euler(a).toQuat()).eulerDegrees();
    EXPECT_NEAR(glm::distance(back, a), 0, 1e-3);
}

TEST(Keyframes, RotationsSlerpAtConstantAngularSpeed) {
    const ParamSpec s = specOf(ParamType::Rotation, Rotation());
    const Param p = Param::animated({{0, Rotation::euler({0, 0, 0}), Interp::Linear}, {10, Rotation::euler({0, 120, 0}), Interp::Linear}});
    for (int f = 0; f <= 10; ++f) {
        const Rotation r = std::get<Rotation>(sampleParam(s, p, f));
        EXPECT_EQ(r.form, Rotation::Form::Quaternion);
        const glm::dquat want = glm::angleAxis(glm::radians(12.0 * f), glm::dvec3(0, 1, 0));
        EXPECT_NEAR(angleBetween(r.quat, want), 0.0, 1e-9) << f;
    }
}

TEST(Keyframes, RotationsTakeTheShorterArc) {
    // q and −q are one rotation: a key written as −q must not send the slerp the long way.
    const ParamSpec s = specOf(ParamType::Rotation, Rotation());
    const glm::dquat q90 = glm::angleAxis(glm::radians(90.0), glm::dvec3(1, 0, 0));
    const Param p = Param::animated({{0, Rotation::quaternion({1, 0, 0, 0}), Interp::Linear}, {2, Rotation::quaternion(-q90), Interp::Linear}});
    const Rotation mid = std::get<Rotation>(sampleParam(s, p, 1));
    EXPECT_NEAR(angleBetween(mid.quat, glm::angleAxis(glm::radians(45.0), glm::dvec3(1, 0, 0))), 0.0, 1e-9);
}

TEST(Keyframes, SmoothRotationsEaseWithSmoothstep) {
    const ParamSpec s = specOf(ParamType::Rotation, Rotation());
    const Param p = Param::animated({{0, Rotation::euler({0, 0, 0}), Interp::Smooth}, {4, Rotation::euler({0, 0, 80}), Interp::Linear}});
    const double u = 0.25, eased = 3 * u * u - 2 * u * u * u;
    const Rotation r = std::get<Rotation>(sampleParam(s, p, 1));
    EXPECT_NEAR(angleBetween(r.quat, glm::angleAxis(glm::radians(80.0 * eased), glm::dvec3(0, 0, 1))), 0.0, 1e-9);
}

TEST(Keyframes, DirectionsFollowTheGreatCircle) {
    const ParamSpec s = specOf(ParamType::Direction, glm::dvec3(0, 1, 0));
    const Param p = Param::animated({{0, glm::dvec3(2, 0, 0), Interp::Linear}, {3, glm::dvec3(0, 0, 5), Interp::Linear}});
    const glm::dvec3 d = std::get<glm::dvec3>(sampleParam(s, p, 1));
    EXPECT_NEAR(glm::length(d), 1.0, 1e-12);
    EXPECT_NEAR(d.x, std::cos(glm::radians(30.0)), 1e-12);
    EXPECT_NEAR(d.z, std::sin(glm::radians(30.0)), 1e-12);
}

TEST(Keyframes, StrokesHoldTheLastKey) {
    const ParamSpec s = specOf(ParamType::Strokes, JsonBlob());
    const JsonBlob a(nlohmann::json{{"in", {{1, 2}}}}), b(nlohmann::json{{"in", {{5, 6}}}});
    // Even a key marked linear holds: strokes cannot be blended.
    const Param p = Param::animated({{1, a, Interp::Linear}, {5, b, Interp::Step}});
    EXPECT_EQ(std::get<JsonBlob>(sampleParam(s, p, 0)), a);
    EXPECT_EQ(std::get<JsonBlob>(sampleParam(s, p, 4)), a);
    EXPECT_EQ(std::get<JsonBlob>(sampleParam(s, p, 5)), b);
    EXPECT_EQ(std::get<JsonBlob>(sampleParam(s, p, 50)), b);
    EXPECT_EQ(checkInterp(s, Interp::Smooth), "strokes are keyed per frame and hold until the next key: only \"step\" applies");
    EXPECT_EQ(checkInterp(s, Interp::Step), "");
}

TEST(Rotation, EulerFollowsTheSceneConvention) {
    // envy::eulerXyzDegrees (core/util/math.h) is the independent reference: R = Rz·Ry·Rx.
    const glm::dvec3 deg(30, -50, 110);
    const glm::dmat3 ours = glm::mat3_cast(Rotation::euler(deg).toQuat());
    const Mat3 ref = eulerXyzDegrees(Vec3(deg));
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(ours[c][r], ref[c][r], 1e-6);
}

TEST(Rotation, QuaternionsAreNormalisedWithPositiveW) {
    const glm::dquat q = Rotation::quaternion({-2, 0, 0, 0}).toQuat();
    EXPECT_NEAR(q.w, 1.0, 1e-15);
}

TEST(ParamCheck, MessagesSayWhatIsWrong) {
    EXPECT_EQ(checkParamValue(floatSpec(0, 2), 3.5), "3.5 is out of range [0, 2]");
    EXPECT_EQ(checkParamValue(floatSpec(0, 2), std::string("a")), "expected float, found \"a\"");
    ParamSpec e = specOf(ParamType::Enum, std::string("foreground"));
    e.choices = {"foreground", "background"};
    EXPECT_EQ(checkParamValue(e, std::string("bg")), "'bg' is not one of: foreground, background");
    EXPECT_EQ(checkParamValue(specOf(ParamType::Direction, glm::dvec3(0, 1, 0)), glm::dvec3(0.0)), "a direction must not be zero");
    ParamSpec c = specOf(ParamType::Color, glm::dvec3(1.0));
    c.min = 0;
    c.max = 10;
    EXPECT_EQ(checkParamValue(c, glm::dvec3(1, -1, 1)), "component 1 (-1) is out of range [0, 10]");
    EXPECT_EQ(checkParamValue(specOf(ParamType::Rotation, Rotation()), Rotation::quaternion({0, 0, 0, 0})),
              "a rotation quaternion must not be zero");
    EXPECT_EQ(checkParamValue(specOf(ParamType::Strokes, JsonBlob()), JsonBlob(nlohmann::json::array())),
              "stroke data must be a JSON object");
}

TEST(ParamTrack, KeysStaySortedAndReplaceOnTheSameFrame) {
    Param p(1.0);
    p.setKey({10, 2.0, Interp::Linear});
    p.setKey({0, 0.0, Interp::Step});
    p.setKey({10, 3.0, Interp::Smooth});
    ASSERT_EQ(p.keys().size(), 2u);
    EXPECT_EQ(p.keys()[0].frame, 0);
    EXPECT_EQ(std::get<double>(p.keys()[1].value), 3.0);
    EXPECT_TRUE(p.removeKey(0));
    EXPECT_FALSE(p.removeKey(0));
    EXPECT_TRUE(p.removeKey(10));
    // The last key's value stays as the constant.
    EXPECT_FALSE(p.isAnimated());
    EXPECT_EQ(std::get<double>(p.constant()), 3.0);
}

TEST(ParamTrack, AnimatedRefusesTwoKeysOnOneFrame) {
    EXPECT_THROW(Param::animated({{1, 1.0, Interp::Linear}, {1, 2.0, Interp::Linear}}), Error);
}

TEST(ParamHash, EqualValuesHashEqual) {
    auto hashOf = [](const ParamValue& v) {
        Hasher h;
        hashParamValue(h, v);
        return h.digest();
    };
    EXPECT_EQ(hashOf(0.5), hashOf(0.5));
    EXPECT_NE(hashOf(0.5), hashOf(0.25));
    EXPECT_NE(hashOf(1), hashOf(1.0));  // an int is not a float
    EXPECT_EQ(hashOf(JsonBlob(nlohmann::json{{"a", 1}, {"b", 2}})), hashOf(JsonBlob(nlohmann::json{{"b", 2}, {"a", 1}})));
}

}  // namespace
}  // namespace envy::nodes
