// The parameter panel's colour swatch and picker mapping (nodes/color_swatch.h), against the
// sRGB standard's values.
#include <gtest/gtest.h>

#include <cmath>

#include "nodes/color_swatch.h"

namespace envy::nodes {
namespace {

TEST(ColorSwatch, TheSrgbTransferMatchesTheStandardsPoints) {
    EXPECT_DOUBLE_EQ(srgbEncode(0.0), 0.0);
    EXPECT_DOUBLE_EQ(srgbEncode(1.0), 1.0);
    EXPECT_NEAR(srgbEncode(0.18), 0.4613561, 1e-6);  // 18% grey is 118/255
    EXPECT_NEAR(srgbEncode(0.002), 0.02584, 1e-12);  // the linear segment: 12.92·c
    for (double c = 0; c <= 1.0; c += 0.01) EXPECT_NEAR(srgbDecode(srgbEncode(c)), c, 1e-12) << c;
    EXPECT_DOUBLE_EQ(srgbEncode(2.0), 1.0);  // clamped
}

TEST(ColorSwatch, AnLdrColourShowsAsItsSrgbBytes) {
    EXPECT_EQ(swatchOf({1, 1, 1}), (std::array<int, 3>{255, 255, 255}));
    EXPECT_EQ(swatchOf({0.18, 0, 1}), (std::array<int, 3>{118, 0, 255}));
    EXPECT_EQ(swatchOf({-0.5, 0, 0}), (std::array<int, 3>{0, 0, 0}));
    EXPECT_EQ(swatchScale({0.2, 0.9, 0.1}), 1.0);
}

TEST(ColorSwatch, AnHdrColourShowsItsHueAndPickingKeepsItsIntensity) {
    const glm::dvec3 tint(4.0, 2.0, 1.0);
    EXPECT_EQ(swatchScale(tint), 4.0);
    const auto sw = swatchOf(tint);  // (1, 0.5, 0.25) encoded
    EXPECT_EQ(sw[0], 255);
    EXPECT_EQ(sw[1], int(std::lround(255 * srgbEncode(0.5))));
    // Picking pure green at that scale: a green of the same intensity.
    const glm::dvec3 green = colourFromPicked({0, 255, 0}, swatchScale(tint));
    EXPECT_DOUBLE_EQ(green.x, 0.0);
    EXPECT_DOUBLE_EQ(green.y, 4.0);
    EXPECT_DOUBLE_EQ(green.z, 0.0);
}

TEST(ColorSwatch, PickingTheShownSwatchGivesBackTheSameSwatch) {
    for (const glm::dvec3 c : {glm::dvec3(0.3, 0.6, 0.9), glm::dvec3(1.5, 0.2, 0.0), glm::dvec3(0.01, 0.02, 0.5)})
        EXPECT_EQ(swatchOf(colourFromPicked(swatchOf(c), swatchScale(c))), swatchOf(c));
}

}  // namespace
}  // namespace envy::nodes
