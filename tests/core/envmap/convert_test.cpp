#include "core/envmap/convert.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/util/error.h"

namespace envy {
namespace {

/// A smooth sky with a soft sun: enough structure to exercise resampling.
Rgb sky(const Vec3& d) {
    const Vec3 sun = glm::normalize(Vec3(0.3f, 0.5f, -0.8f));
    const float s = std::exp(40.0f * (glm::dot(d, sun) - 1.0f));
    return Rgb(0.2f + 0.1f * d.y, 0.3f + 0.2f * std::max(d.y, 0.0f), 0.5f + 0.3f * d.x * d.x) + Rgb(50, 40, 30) * s;
}

LatLongMap skyLatLong(int h) {
    LatLongMap m(2 * h, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < 2 * h; ++x) m.at(x, y) = sky(m.direction(x + 0.5f, y + 0.5f));
    return m;
}

CubeMap skyCube(int n) {
    CubeMap m(n);
    for (size_t k = 0; k < m.texelCount(); ++k) m[k] = sky(m.direction(k));
    return m;
}

void expectEnergyClose(const Rgb& a, const Rgb& b, double rel) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], rel * std::abs(b[c])) << "channel " << c;
}

TEST(LatLong, OpenExrDirections) {
    LatLongMap m(64, 32);
    // Image centre looks down +Z; the top row is +Y; x grows towards −X.
    EXPECT_NEAR(glm::distance(m.direction(32, 16), Vec3(0, 0, 1)), 0, 1e-6);
    EXPECT_NEAR(m.direction(10, 0).y, 1, 1e-6);
    EXPECT_NEAR(glm::distance(m.direction(48, 16), Vec3(-1, 0, 0)), 0, 1e-6);
    const Vec3 d = glm::normalize(Vec3(0.3f, -0.4f, 0.5f));
    EXPECT_NEAR(glm::distance(m.direction(m.pixelPosition(d).x, m.pixelPosition(d).y), d), 0, 1e-5);
    double sum = 0;
    for (int y = 0; y < 32; ++y) sum += m.rowSolidAngle(y) * 64;
    EXPECT_NEAR(sum, 4 * kPiD, 1e-9);
    EXPECT_THROW(LatLongMap(ImageRgb(10, 10)), Error);
}

TEST(Convert, LatLongToCubeAndBackPreserveEnergy) {
    const LatLongMap ll = skyLatLong(128);
    const CubeMap cube = latLongToCube(ll, 32);
    expectEnergyClose(cube.integral(), ll.integral(), 0.005);
    const LatLongMap back = cubeToLatLong(cube, 64);
    expectEnergyClose(back.integral(), ll.integral(), 0.005);
    // And the values agree where the map is smooth.
    EXPECT_NEAR(back.sampleBilinear(Vec3(0, -1, 0)).r, sky(Vec3(0, -1, 0)).r, 0.02);
}

TEST(Convert, DownsampleIsExactInEnergyAndChainsConsistently) {
    const CubeMap m = skyCube(64);
    const CubeMap d32 = downsample(m, 32), d8 = downsample(m, 8), d8b = downsample(downsample(m, 16), 8);
    expectEnergyClose(d32.integral(), m.integral(), 1e-5);
    expectEnergyClose(d8.integral(), m.integral(), 1e-5);
    for (size_t k = 0; k < d8.texelCount(); ++k) EXPECT_NEAR(glm::distance(d8[k], d8b[k]), 0, 1e-3 * (1 + d8[k].r));
    EXPECT_THROW(downsample(m, 24), Error);
}

TEST(Convert, ResampleUpAndDownKeepsEnergy) {
    const CubeMap m = skyCube(16);
    expectEnergyClose(resample(m, 48).integral(), m.integral(), 0.005);
    expectEnergyClose(resample(m, 12).integral(), m.integral(), 0.005);
}

TEST(Convert, HemispheresShowPolesAtDiscCentres) {
    CubeMap m(8);
    for (size_t k = 0; k < m.texelCount(); ++k) m[k] = Rgb(m.direction(k).y > 0 ? 1.0f : 0.0f, m.direction(k).y < 0 ? 1.0f : 0.0f, 0);
    const ImageRgb h = hemispheres(m, 32);
    EXPECT_EQ(h.width, 64);
    EXPECT_EQ(h.at(16, 16), Rgb(1, 0, 0));   // top disc centre: +Y
    EXPECT_EQ(h.at(48, 16), Rgb(0, 1, 0));   // bottom disc centre: −Y
    EXPECT_EQ(h.at(0, 0), Rgb(0));           // outside the discs
}

}  // namespace
}  // namespace envy
