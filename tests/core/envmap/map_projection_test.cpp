#include "core/envmap/map_projection.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/envmap/convert.h"
#include "core/util/error.h"

namespace envy {
namespace {

// Directions chosen by hand with their expected image points, worked out from the stated
// conventions (latlong.h: centre column +Z, x towards −X, top row +Y; hemispheres: angular
// discs, top seen from above with +X right and −Z up).
TEST(MapProjection, KnownDirectionsLandWhereTheConventionsSay) {
    const MapLayout ll{MapProjection::LatLong, 16};  // 32 × 16
    EXPECT_NEAR(glm::distance(*ll.position(Vec3(0, 0, 1)), Vec2(16, 8)), 0, 1e-4);
    EXPECT_NEAR(glm::distance(*ll.position(Vec3(-1, 0, 0)), Vec2(24, 8)), 0, 1e-4);  // a quarter turn right
    EXPECT_NEAR(glm::distance(*ll.position(Vec3(1, 0, 0)), Vec2(8, 8)), 0, 1e-4);
    EXPECT_NEAR(ll.position(Vec3(0, 1, 0))->y, 0, 1e-4);
    EXPECT_NEAR(ll.position(Vec3(0, -1, 0))->y, 16, 1e-4);
    // 45° up towards +Z: a quarter of the height above the centre.
    EXPECT_NEAR(glm::distance(*ll.position(Vec3(0, 1, 1)), Vec2(16, 4)), 0, 1e-4);

    const MapLayout hs{MapProjection::Hemispheres, 16};  // discs of radius 8 centred at (8, 8) and (24, 8)
    EXPECT_NEAR(glm::distance(*hs.position(Vec3(0, 1, 0)), Vec2(8, 8)), 0, 1e-4);
    EXPECT_NEAR(glm::distance(*hs.position(Vec3(0, -1, 0)), Vec2(24, 8)), 0, 1e-4);
    // On the horizon the angle from the pole is 90°: the rim. Top: −Z up, +X right.
    EXPECT_NEAR(glm::distance(*hs.position(Vec3(0, 1e-7f, -1)), Vec2(8, 0)), 0, 1e-3);
    EXPECT_NEAR(glm::distance(*hs.position(Vec3(1, 1e-7f, 0)), Vec2(16, 8)), 0, 1e-3);
    // Bottom seen from below: +Z up, +X right.
    EXPECT_NEAR(glm::distance(*hs.position(Vec3(0, -1e-7f, 1)), Vec2(24, 0)), 0, 1e-3);
    // 45° from the zenith towards +X: halfway to the rim.
    EXPECT_NEAR(glm::distance(*hs.position(Vec3(1, 1, 0)), Vec2(12, 8)), 0, 1e-4);
    EXPECT_FALSE(hs.position(Vec3(0)).has_value());
}

TEST(MapProjection, PositionAndDirectionAreInverse) {
    for (MapProjection p : {MapProjection::LatLong, MapProjection::Hemispheres}) {
        const MapLayout l{p, 32};
        int checked = 0;
        for (int y = 0; y < l.height(); y += 3)
            for (int x = 0; x < l.width(); x += 3) {
                const Vec2 at(float(x) + 0.5f, float(y) + 0.5f);
                const auto d = l.direction(at);
                if (!d) continue;
                ++checked;
                EXPECT_NEAR(glm::length(*d), 1, 1e-5);
                EXPECT_NEAR(glm::distance(*l.position(*d), at), 0, 2e-3) << toString(p) << " " << x << "," << y;
            }
        EXPECT_GT(checked, 100);
    }
}

TEST(MapProjection, TheImageOutsideTheDiscsShowsNoDirection) {
    const MapLayout hs{MapProjection::Hemispheres, 20};
    EXPECT_FALSE(hs.direction(Vec2(0.5f, 0.5f)).has_value());  // a corner
    EXPECT_FALSE(hs.direction(Vec2(-1, 10)).has_value());
    EXPECT_FALSE(hs.direction(Vec2(10, 21)).has_value());
    EXPECT_TRUE(hs.direction(Vec2(10, 10)).has_value());
}

TEST(MapProjection, TheProjectedImageIsWhatTheDirectionsSample) {
    // A map whose texels say their own direction: each image pixel must show (to the
    // resamplers' accuracy) the direction MapLayout gives its centre.
    CubeMap m(16);
    for (size_t k = 0; k < m.texelCount(); ++k) m[k] = m.direction(k) + Rgb(2);  // positive
    for (MapProjection p : {MapProjection::LatLong, MapProjection::Hemispheres}) {
        const MapLayout l{p, 24};
        const ImageRgb img = projectMap(m, l);
        ASSERT_EQ(img.width, l.width());
        ASSERT_EQ(img.height, l.height());
        double worst = 0;
        for (int y = 0; y < l.height(); ++y)
            for (int x = 0; x < l.width(); ++x)
                if (auto d = l.direction(Vec2(float(x) + 0.5f, float(y) + 0.5f)))
                    worst = std::max(worst, double(glm::distance(img.at(x, y) - Rgb(2), *d)));
                else
                    EXPECT_EQ(img.at(x, y), Rgb(0));
        EXPECT_LT(worst, 0.08) << toString(p);  // a texel of 16² spans ~0.1 rad
    }
    // The hemispheres are exactly what `envylight select` writes delta.png with.
    const ImageRgb a = projectMap(m, {MapProjection::Hemispheres, 24}), b = hemispheres(m, 24);
    EXPECT_EQ(a.pixels, b.pixels);
}

TEST(MapProjection, AzimuthAndElevation) {
    EXPECT_NEAR(azimuthElevation(Vec3(0, 0, 1)).x, 0, 1e-4);
    EXPECT_NEAR(azimuthElevation(Vec3(1, 0, 0)).x, 90, 1e-4);
    EXPECT_NEAR(azimuthElevation(Vec3(-1, 0, 0)).x, -90, 1e-4);
    EXPECT_NEAR(azimuthElevation(Vec3(0, 1, 0)).y, 90, 1e-4);
    EXPECT_NEAR(azimuthElevation(Vec3(0, -1, 1)).y, -45, 1e-4);
}

TEST(MapProjection, NamesParseAndABadOneSaysTheChoices) {
    EXPECT_EQ(parseMapProjection("hemispheres", "x"), MapProjection::Hemispheres);
    EXPECT_EQ(parseMapProjection(toString(MapProjection::LatLong), "x"), MapProjection::LatLong);
    try {
        parseMapProjection("cube", "--map-view");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("latlong or hemispheres"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("--map-view"), std::string::npos);
    }
}

}  // namespace
}  // namespace envy
