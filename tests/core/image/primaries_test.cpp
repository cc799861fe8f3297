// Tests for core/image/primaries.h against published matrices.
#include "core/image/primaries.h"

#include <gtest/gtest.h>

namespace envy {
namespace {

void expectMatrix(const glm::dmat3& m, const double rows[3][3], double tol) {
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(m[c][r], rows[r][c], tol) << r << "," << c;  // glm is column-major
}

TEST(Primaries, Rec709ToXyzIsTheIec61966Matrix) {
    const double srgb[3][3] = {{0.4123908, 0.3575843, 0.1804808},
                               {0.2126390, 0.7151687, 0.0721923},
                               {0.0193308, 0.1191948, 0.9505322}};
    expectMatrix(rgbToXyz(Chromaticities::rec709()), srgb, 1e-6);
    EXPECT_TRUE(Chromaticities::rec709().isRec709(0.0));
    EXPECT_EQ(rgbToRec709(Chromaticities::rec709()), glm::dmat3(1.0));
}

TEST(Primaries, BradfordD65ToD50IsTheLindbloomMatrix) {
    // Bruce Lindbloom's published Bradford D65 → D50 matrix (whites from xy 0.3127/0.3290 and
    // 0.3457/0.3585, so agreement is to ~1e-4).
    const double d65ToD50[3][3] = {{1.0478112, 0.0228866, -0.0501270},
                                   {0.0295424, 0.9904844, -0.0170491},
                                   {-0.0092345, 0.0150436, 0.7521316}};
    expectMatrix(bradfordAdaptation({0.3127, 0.3290}, {0.3457, 0.3585}), d65ToD50, 3e-4);
}

TEST(Primaries, DisplayP3ToRec709IsThePublishedMatrix) {
    Chromaticities p3;
    p3.red = {0.680, 0.320}, p3.green = {0.265, 0.690}, p3.blue = {0.150, 0.060};
    // As published by colour-science (Display P3 and sRGB share D65, so no adaptation).
    const double p3To709[3][3] = {{1.2249401763, -0.2249401763, 0.0},
                                  {-0.0420569547, 1.0420569547, 0.0},
                                  {-0.0196375546, -0.0786360456, 1.0982736001}};
    expectMatrix(rgbToRec709(p3), p3To709, 1e-8);
}

}  // namespace
}  // namespace envy
