#include "core/envmap/cubemap.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace envy {
namespace {

TEST(CubeMap, SolidAnglesSumToFourPi) {
    for (int n : {1, 2, 3, 8, 64}) {
        double sum = 0;
        for (float w : CubeGeometry::of(n).solidAngles) sum += w;
        EXPECT_NEAR(sum, 4 * kPiD, 1e-4) << "N = " << n;
    }
}

TEST(CubeMap, SolidAngleMatchesBruteForceIntegration) {
    // ∫∫ da db / (1 + a² + b²)^{3/2} over a texel, by a fine midpoint rule.
    const int n = 4;
    const auto& g = CubeGeometry::of(n);
    for (int i : {0, 1, 3}) {
        for (int j : {0, 2}) {
            const double a0 = -1 + 2.0 * i / n, b0 = -1 + 2.0 * j / n, h = 2.0 / n / 400;
            double sum = 0;
            for (int u = 0; u < 400; ++u)
                for (int v = 0; v < 400; ++v) {
                    const double a = a0 + (u + 0.5) * h, b = b0 + (v + 0.5) * h;
                    sum += h * h / std::pow(1 + a * a + b * b, 1.5);
                }
            EXPECT_NEAR(g.solidAngles[size_t(j * n + i)], sum, 1e-6);
        }
    }
}

TEST(CubeMap, FaceOrderAndAxesFollowOpenExr) {
    // Imf::CubeMap::direction: +X (1, a, b), −X (−1, a, b), +Y (a, 1, b), −Y (a, −1, b),
    // +Z (a, b, 1), −Z (a, b, −1).
    EXPECT_EQ(cubeCoordOf(Vec3(1, 0, 0)).face, Face::PosX);
    EXPECT_EQ(cubeCoordOf(Vec3(-1, 0, 0)).face, Face::NegX);
    EXPECT_EQ(cubeCoordOf(Vec3(0, 1, 0)).face, Face::PosY);
    EXPECT_EQ(cubeCoordOf(Vec3(0, -1, 0)).face, Face::NegY);
    EXPECT_EQ(cubeCoordOf(Vec3(0, 0, 1)).face, Face::PosZ);
    EXPECT_EQ(cubeCoordOf(Vec3(0, 0, -1)).face, Face::NegZ);
    const CubeCoord c = cubeCoordOf(Vec3(-2, 0.5, -1));
    EXPECT_EQ(c.face, Face::NegX);
    EXPECT_FLOAT_EQ(c.a, 0.25f);
    EXPECT_FLOAT_EQ(c.b, -0.5f);
    const Vec3 d = directionOf(Face::PosY, 0.5f, -0.25f);
    EXPECT_NEAR(glm::length(d), 1.0f, 1e-6f);
    EXPECT_NEAR(d.x / d.y, 0.5f, 1e-6f);
    EXPECT_NEAR(d.z / d.y, -0.25f, 1e-6f);
}

TEST(CubeMap, DirectionAndLookupRoundTrip) {
    CubeMap m(8);
    for (size_t k = 0; k < m.texelCount(); ++k) EXPECT_EQ(m.texelIndexOf(m.direction(k)), k);
    std::mt19937 rng(3);
    std::normal_distribution<float> g;
    for (int t = 0; t < 1000; ++t) {
        const Vec3 d = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
        const CubeCoord c = cubeCoordOf(d);
        const Vec3 back = directionOf(c.face, c.a, c.b);
        EXPECT_NEAR(glm::distance(back, d), 0.0f, 1e-5f);
    }
}

TEST(CubeMap, BilinearIsExactAtCentresAndSeamlessAcrossFaces) {
    CubeMap m(8);
    // A linear function of the direction is smooth across face edges.
    for (size_t k = 0; k < m.texelCount(); ++k) {
        const Vec3 d = m.direction(k);
        m[k] = Rgb(1 + d.x, 2 + d.y, 3 + d.z);
    }
    for (size_t k = 0; k < m.texelCount(); k += 7) EXPECT_NEAR(glm::distance(m.sampleBilinear(m.direction(k)), m[k]), 0, 1e-5);
    // Directions right on an edge: both sides agree with the function to interpolation accuracy.
    for (float t : {-0.9f, -0.3f, 0.2f, 0.8f}) {
        const Vec3 d = glm::normalize(Vec3(1, 1, t));
        const Rgb expect(1 + d.x, 2 + d.y, 3 + d.z);
        EXPECT_NEAR(glm::distance(m.sampleBilinear(d), expect), 0, 0.05f);
    }
}

TEST(CubeMap, StatisticsOfConstantAndPeakedMaps) {
    CubeMap m(16, Rgb(2, 4, 6));
    EXPECT_NEAR(m.integral().g, 16 * kPiD, 1e-3);
    EXPECT_NEAR(m.meanIntensity(), 4.0f, 1e-5f);
    const Vec3 sun = glm::normalize(Vec3(-0.59f, 0.06f, 0.81f));
    m[m.texelIndexOf(sun)] = Rgb(1000);
    EXPECT_LT(glm::distance(m.brightestDirection(), sun), 2.0f / 16);
}

TEST(CubeMap, ArithmeticRequiresMatchingResolution) {
    CubeMap a(4, Rgb(1)), b(4, Rgb(2)), c(8);
    EXPECT_EQ((a + b)[5], Rgb(3));
    EXPECT_EQ((b - a)[5], Rgb(1));
    EXPECT_EQ((a * Rgb(0.5f, 1, 2))[0], Rgb(0.5f, 1, 2));
    EXPECT_THROW(a += c, Error);
}

}  // namespace
}  // namespace envy
