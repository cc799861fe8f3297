// The viewer's map views without a widget (nodes/map_view.h): the projections' images and
// overlays against independent computations on tiny maps.
#include "nodes/map_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/edit/selection.h"
#include "core/util/error.h"

namespace envy::nodes {
namespace {

const MapLayout kLayouts[] = {{MapProjection::LatLong, 24}, {MapProjection::Hemispheres, 24}};

/// A Layers value over an 8² map: fg the texels of a cap around \p axis, bg the rest, mask the cap.
std::shared_ptr<const LayersValue> capLayers(const Vec3& axis, float degrees) {
    CubeMap fg(8), bg(8), mask(8);
    for (size_t k = 0; k < fg.texelCount(); ++k) {
        const Vec3 d = fg.direction(k);
        const Rgb L = Rgb(0.2f + 0.1f * d.y, 0.3f, 0.4f);
        if (glm::dot(d, glm::normalize(axis)) > std::cos(glm::radians(degrees))) {
            fg[k] = L * 10.0f;
            mask[k] = Rgb(1);
        } else {
            bg[k] = L;
        }
    }
    return std::make_shared<LayersValue>(std::make_shared<const CubeMap>(fg), std::make_shared<const CubeMap>(bg), nullptr,
                                         std::make_shared<const CubeMap>(mask));
}

TEST(MapView, ShowsTheLayerAskedAndRefusesOutputsWithoutAMap) {
    auto l = capLayers(Vec3(0, 1, 0), 40);
    EXPECT_EQ(viewedMap(l, ImageLayer::Foreground, "x").get(), l->foregroundPtr().get());
    EXPECT_EQ(viewedMap(l, ImageLayer::Background, "x").get(), l->backgroundPtr().get());
    const auto sum = viewedMap(l, ImageLayer::Sum, "x");
    for (size_t k = 0; k < sum->texelCount(); ++k) ASSERT_EQ((*sum)[k], l->foreground()[k] + l->background()[k]);
    const ValuePtr img = std::make_shared<ImageValue>(ImageRgb(2, 2), ImageLayer::Sum);
    try {
        viewedMap(img, ImageLayer::Sum, "node 'render'");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("node 'render'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("Image"), std::string::npos) << e.what();
    }
    EXPECT_THROW(makeMapView({img, ImageLayer::Sum, nullptr}, kLayouts[0], {}), Error);
    EXPECT_EQ(parseImageLayer("fg", "x"), ImageLayer::Foreground);
    EXPECT_EQ(parseImageLayer("background", "x"), ImageLayer::Background);
    EXPECT_THROW(parseImageLayer("both", "x"), Error);
}

TEST(MapView, TheOutlineIsExactlyTheMasksBoundaryAsDrawn) {
    // A random mask: the outline is every pixel inside whose 4-neighbour (with a direction;
    // lat-long wrapping at the seam) is outside — here read with sampleNearest().
    std::mt19937 rng(3);
    CubeMap mask(4);
    for (size_t k = 0; k < mask.texelCount(); ++k) mask[k] = rng() % 3 == 0 ? Rgb(0, 1, 0) : Rgb(0);
    for (const MapLayout& l : kLayouts) {
        const std::vector<uint8_t> edge = maskOutline(l, mask);
        auto in = [&](int x, int y) -> int {
            if (l.projection == MapProjection::LatLong) x = (x + l.width()) % l.width();
            const auto d = l.direction(Vec2(float(x) + 0.5f, float(y) + 0.5f));
            if (x < 0 || x >= l.width() || y < 0 || y >= l.height() || !d) return -1;
            return mask.sampleNearest(*d) != Rgb(0) ? 1 : 0;
        };
        size_t count = 0;
        for (int y = 0; y < l.height(); ++y)
            for (int x = 0; x < l.width(); ++x) {
                const bool boundary =
                    in(x, y) == 1 && (in(x - 1, y) == 0 || in(x + 1, y) == 0 || in(x, y - 1) == 0 || in(x, y + 1) == 0);
                ASSERT_EQ(edge[size_t(y) * size_t(l.width()) + size_t(x)] != 0, boundary) << toString(l.projection) << " " << x << "," << y;
                count += boundary;
            }
        EXPECT_GT(count, 20u);
    }
    // A full and an empty mask have no boundary.
    for (const MapLayout& l : kLayouts)
        for (float v : {0.0f, 1.0f}) {
            const auto e = maskOutline(l, CubeMap(4, Rgb(v)));
            EXPECT_EQ(std::count(e.begin(), e.end(), uint8_t(1)), 0);
        }
}

TEST(MapView, ACapsOutlineIsARingAtTheCapsAngle) {
    // On the top hemisphere disc, angle from the zenith = distance from the disc centre.
    const MapLayout l{MapProjection::Hemispheres, 64};
    auto layers = capLayers(Vec3(0, 1, 0), 45);
    const MapView v = makeMapView({layers, ImageLayer::Sum, nullptr}, l, {true, false, false, false});
    EXPECT_EQ(v.note, "");
    size_t ring = 0;
    for (int y = 0; y < l.height(); ++y)
        for (int x = 0; x < l.width(); ++x) {
            const uint8_t* p = &v.overlay[(size_t(y) * size_t(l.width()) + size_t(x)) * 4];
            if (p[3] == 0) continue;
            ++ring;
            ASSERT_LT(x, 64) << "only the top disc holds the cap";
            const float r = glm::length(Vec2(float(x) + 0.5f, float(y) + 0.5f) - Vec2(32, 32)) / 32.0f;
            EXPECT_NEAR(r * 90.0f, 45.0f, 12.0f);  // an 8² texel spans ~11°
        }
    EXPECT_GT(ring, size_t(2 * 3.14 * 16 * 0.8));  // a closed ring of radius ~16 px
}

TEST(MapView, DeltaIsGreenWherePositiveAndRedWhereNegative) {
    CubeMap delta(4);
    for (size_t k = 0; k < delta.texelCount(); ++k) {
        const float y = delta.direction(k).y;
        delta[k] = y > 0.5f ? Rgb(0, 0, 0) + Rgb(1, 1, 1) * y : y < -0.5f ? Rgb(-2, -2, -2) : Rgb(0);
    }
    const CubeMap view = deltaView(delta);  // what envy.Select's "delta" output holds
    for (const MapLayout& l : kLayouts) {
        std::vector<uint8_t> rgba(size_t(l.width()) * size_t(l.height()) * 4, 0);
        paintDelta(l, view, rgba);
        for (int y = 0; y < l.height(); ++y)
            for (int x = 0; x < l.width(); ++x) {
                const auto d = l.direction(Vec2(float(x) + 0.5f, float(y) + 0.5f));
                const uint8_t* p = &rgba[(size_t(y) * size_t(l.width()) + size_t(x)) * 4];
                const float v = d ? delta.sampleNearest(*d).g : 0;
                if (v > 0) EXPECT_TRUE(p[1] > 200 && p[0] < 100 && p[3] > 0) << x << "," << y;
                else if (v < 0) EXPECT_TRUE(p[0] > 200 && p[1] < 100 && p[3] > 0) << x << "," << y;
                else EXPECT_EQ(p[3], 0) << x << "," << y;
            }
    }
}

TEST(MapView, TheBrightestDirectionIsTheArgmaxAndLandsOnItsPixel) {
    auto layers = capLayers(Vec3(1, 0.3f, -0.5f), 20);
    // One texel outshines the rest of the foreground.
    CubeMap fg = layers->foreground();
    size_t best = 0;
    for (size_t k = 0; k < fg.texelCount(); ++k)
        if (fg[k] != Rgb(0)) best = k;
    fg[best] = Rgb(500);
    auto l2 = std::make_shared<LayersValue>(std::make_shared<const CubeMap>(fg), layers->backgroundPtr(), nullptr, layers->selectionMask());
    size_t argmax = 0;
    for (size_t k = 0; k < fg.texelCount(); ++k)
        if (luminance(fg[k]) > luminance(fg[argmax])) argmax = k;
    ASSERT_EQ(argmax, best);
    for (const MapLayout& l : kLayouts) {
        const MapView v = makeMapView({l2, ImageLayer::Foreground, nullptr}, l, {false, false, true, false});
        ASSERT_EQ(v.markers.size(), 1u);
        EXPECT_EQ(v.markers[0].label, "ω_c");
        EXPECT_NEAR(glm::distance(v.markers[0].direction, fg.direction(argmax)), 0, 1e-5);
        // The image is brightest around the marker: the pixel under it reads that texel.
        const auto r = readMap(v, v.markers[0].position);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->texel, argmax);
        EXPECT_EQ(r->radiance, Rgb(500));
        const Vec2 p = v.markers[0].position;
        float brightest = 0;
        Vec2 at(0);
        for (int y = 0; y < l.height(); ++y)
            for (int x = 0; x < l.width(); ++x)
                if (luminance(v.image.at(x, y)) > brightest) brightest = luminance(v.image.at(x, y)), at = Vec2(x + 0.5f, y + 0.5f);
        EXPECT_LT(glm::distance(at, p), 4.0f) << toString(l.projection);
    }
}

TEST(MapView, TheReadoutGivesDirectionAngleAndTexel) {
    auto layers = capLayers(Vec3(0, 1, 0), 30);
    for (const MapLayout& l : kLayouts) {
        const MapView v = makeMapView({layers, ImageLayer::Background, nullptr}, l, {});
        // A texel centre, so the round trip through the image stays inside the texel.
        const Vec3 d = layers->background().direction(layers->background().texelIndexOf(Vec3(0.3f, -0.4f, 0.8f)));
        const auto r = readMap(v, *l.position(d));
        ASSERT_TRUE(r);
        EXPECT_NEAR(glm::distance(r->direction, d), 0, 1e-3);
        EXPECT_NEAR(r->elevation, glm::degrees(std::asin(d.y)), 0.1);
        EXPECT_NEAR(r->azimuth, glm::degrees(std::atan2(d.x, d.z)), 0.1);
        EXPECT_EQ(r->texel, layers->background().texelIndexOf(d));
        EXPECT_EQ(r->radiance, layers->background()[r->texel]);
    }
    const MapView h = makeMapView({layers, ImageLayer::Sum, nullptr}, kLayouts[1], {});
    EXPECT_FALSE(readMap(h, Vec2(0.5f, 0.5f)));  // a corner outside the discs
}

TEST(MapView, TranslationMarksAndTheArrowFollowTheGreatCircle) {
    // In front (+Z, away from the lat-long seam) and above the horizon (one disc).
    const Vec3 from = glm::normalize(Vec3(0.2f, 0.7f, 0.6f)), to = glm::normalize(Vec3(-0.6f, 0.2f, 0.7f));
    TranslationMarks t;
    t.reference = from;
    t.target = to;
    t.applied = to;
    t.hasPivot = true;
    t.pivotDirection = glm::normalize(Vec3(0, 1, 0.1f));
    auto layers = capLayers(Vec3(0, 1, 0), 30)->withTranslationMarks(t);
    for (const MapLayout& l : kLayouts) {
        const MapView v = makeMapView({layers, ImageLayer::Sum, nullptr}, l, {false, false, false, true});
        ASSERT_EQ(v.markers.size(), 3u);  // ω_r, ω_t, pivot (ω_r′ = ω_t at amount 1)
        EXPECT_EQ(v.markers[0].label, "ω_r");
        EXPECT_NEAR(glm::distance(v.markers[0].position, *l.position(from)), 0, 1e-4);
        EXPECT_EQ(v.markers[1].label, "ω_t");
        EXPECT_EQ(v.markers[2].label, "pivot");
        ASSERT_EQ(v.arrows.size(), 1u);  // no seam or disc change on this arc
        EXPECT_NEAR(glm::distance(v.arrows[0].front(), *l.position(from)), 0, 1e-3);
        EXPECT_NEAR(glm::distance(v.arrows[0].back(), *l.position(to)), 0, 1e-3);
        const Vec3 normal = glm::normalize(glm::cross(from, to));
        for (const Vec2& p : v.arrows[0]) EXPECT_NEAR(glm::dot(*l.direction(p), normal), 0, 0.02);
    }
    // Edits downstream do not carry the marks.
    EXPECT_FALSE(layers->withLayer(LayerTarget::Foreground, layers->foregroundPtr())->translationMarks());
    // Without marks the toggle draws nothing.
    const MapView plain = makeMapView({capLayers(Vec3(0, 1, 0), 30), ImageLayer::Sum, nullptr}, kLayouts[0], {false, false, false, true});
    EXPECT_TRUE(plain.markers.empty());
}

TEST(MapView, AnArcAcrossTheSeamOrTheHorizonIsSplit) {
    // Behind the viewer (−Z) from one side of the seam to the other.
    const MapLayout ll{MapProjection::LatLong, 32};
    const auto across = greatCirclePath(ll, glm::normalize(Vec3(0.3f, 0, -1)), glm::normalize(Vec3(-0.3f, 0, -1)));
    EXPECT_EQ(across.size(), 2u);
    const MapLayout hs{MapProjection::Hemispheres, 32};
    const auto down = greatCirclePath(hs, glm::normalize(Vec3(0, 1, 1)), glm::normalize(Vec3(0, -1, 1)));
    ASSERT_EQ(down.size(), 2u);
    EXPECT_LT(down[0].back().x, 32);  // the top disc
    EXPECT_GE(down[1].front().x, 32);  // then the bottom disc
}

TEST(MapView, AToggledOverlayWithNothingToShowSaysSo) {
    auto env = std::make_shared<EnvMapValue>(CubeMap(4, Rgb(1)));
    const MapView v = makeMapView({env, ImageLayer::Sum, nullptr}, kLayouts[0], {true, true, false, false});
    EXPECT_NE(v.note.find("no selection mask"), std::string::npos) << v.note;
    EXPECT_NE(v.note.find("no Select upstream"), std::string::npos) << v.note;
    EXPECT_EQ(std::count(v.overlay.begin(), v.overlay.end(), uint8_t(0)), std::ptrdiff_t(v.overlay.size()));
}

}  // namespace
}  // namespace envy::nodes
