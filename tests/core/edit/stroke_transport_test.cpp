// The strokes' average transport counts only what they see of the scene
// (core/edit/stroke_transport.h): pixels that see the map are dropped, edge pixels lose
// their missed sub-samples' weight, a stroke that sees no geometry is refused; and the
// selection near a silhouette no longer grabs the sky behind it.
#include "core/edit/stroke_transport.h"

#include <gtest/gtest.h>

#include "core/edit/selection.h"
#include "core/scene/raytracer.h"
#include "core/transport/precompute.h"
#include "core/util/error.h"
#include "tests/core/edit/toy_scene.h"
#include "tests/core/transport/transport_test_util.h"

namespace envy {
namespace {

using test::dab;

constexpr int kImage = 32, kLight = 8, kEdit = 16;

/// A dab on the toy sphere's upper right rim (the sphere fills the image's inscribed disc):
/// part of its pixels see the sphere, the rest the map.
StrokeSet rimStrokes() {
    StrokeSet s;
    s.in = {dab(test::spherePixelOf(glm::normalize(Vec3(1.0f, 1.0f, 0.05f)), kImage), 3.0f)};
    s.out = {dab(test::spherePixelOf(glm::normalize(Vec3(-0.5f, -0.3f, 0.8f)), kImage), 2.0f)};
    return s;
}

TEST(StrokeTransport, AveragesOnlyThePixelsThatSeeTheScene) {
    auto t = test::sphereScene(kImage, kLight, test::ToyMaterial{0.3f, 0.6f, 60.0f});
    const auto px = rasterizeGroup(rimStrokes(), "in", kImage, kImage);
    std::vector<uint32_t> hits;
    for (uint32_t p : px)
        if (t->pixel(p).coverage > 0) hits.push_back(p);
    ASSERT_GT(hits.size(), 4u);
    ASSERT_LT(hits.size() + 4, px.size()) << "the dab must straddle the silhouette";

    const StrokeTransport st = averageTransport(*t, px, kEdit);
    EXPECT_EQ(st.strokePixels, px.size());
    EXPECT_EQ(st.missedPixels, px.size() - hits.size());
    EXPECT_EQ(st.unresolvedEdgePixels, 0u);
    EXPECT_EQ(st.pixels, hits);
    EXPECT_DOUBLE_EQ(st.coverage, double(hits.size()));
    // Brute force: the plain mean of the sphere pixels' rows, the sky's spike absent.
    for (size_t j = 0; j < st.rows.size(); ++j) {
        double sum = 0;
        for (uint32_t p : hits) sum += t->row(p)[j].g;
        ASSERT_NEAR(st.rows[j].g, sum / double(hits.size()), 1e-7 + 1e-5 * sum / double(hits.size())) << j;
    }
    const std::string note = droppedPixelsNote(st, "in");
    EXPECT_NE(note.find(std::to_string(st.missedPixels) + " of " + std::to_string(px.size()) + " pixels of the in strokes"),
              std::string::npos)
        << note;
    EXPECT_NE(note.find("see only the environment map"), std::string::npos) << note;
}

TEST(StrokeTransport, AStrokeThatSeesOnlyTheMapIsRefusedNamingItsGroup) {
    auto t = test::sphereScene(kImage, kLight, test::ToyMaterial{});
    StrokeSet s = rimStrokes();
    s.source = "strokes.json";
    s.in = {dab(Vec2(1.5f, 1.5f), 1.0f)};  // the image's corner, off the sphere
    const auto px = rasterizeGroup(s, "in", kImage, kImage);
    try {
        averageTransport(*t, px, kEdit, {}, nullptr, groupWhere(s, "in"));
        FAIL() << "a stroke on the sky was averaged";
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), "strokes.json: /in");
        EXPECT_NE(e.what_only().find("none of the " + std::to_string(px.size()) + " pixels the strokes cover sees the scene"),
                  std::string::npos)
            << e.what();
    }
    SelectOptions o;
    o.meanAlbedo = 0.5f;
    EXPECT_THROW(selectFeature(test::sunMap(kEdit, Vec3(0, 0, 1), 8, Rgb(100), Rgb(1)), *t, s, o), Error);
}

TEST(StrokeTransport, ASelectionOnTheSilhouetteDoesNotGrabTheSkyBehindIt) {
    // The map is bright behind the sphere (−Z, what the rim's sky pixels see) and has a
    // sun ahead. Averaged with the sky pixels, t̄_in had a density of ~½/Ω_j at −Z and the
    // selection took the sky behind for the feature.
    auto t = test::sphereScene(kImage, kLight, test::ToyMaterial{0.3f, 0.6f, 60.0f});
    CubeMap env = test::sunMap(kEdit, glm::normalize(Vec3(1.0f, 1.0f, 0.6f)), 10.0f, Rgb(200), Rgb(0.5f));
    const float behind = std::cos(glm::radians(12.0f));
    for (size_t k = 0; k < env.texelCount(); ++k)
        if (-env.direction(k).z > behind) env[k] = Rgb(4.0f);
    const StrokeSet s = rimStrokes();
    SelectOptions o;
    o.meanAlbedo = 0.3f;
    const Selection sel = selectFeature(env, *t, s, o);
    EXPECT_GT(sel.layers.context->in.missedPixels, 4u);
    for (size_t k = 0; k < env.texelCount(); ++k)
        if (-env.direction(k).z > behind) EXPECT_EQ(sel.mask[k], Rgb(0)) << "sky texel " << k << " behind the sphere selected";
    // The same as selecting from the sphere pixels alone.
    const auto hits = sel.layers.context->in.pixels;
    const Selection alone = selectFromTransport(env, averageTransport(*t, hits, kEdit),
                                                averageTransport(*t, rasterizeGroup(s, "out", kImage, kImage), kEdit), s, o);
    EXPECT_EQ(alone.mask.texels().size(), sel.mask.texels().size());
    for (size_t k = 0; k < env.texelCount(); ++k) ASSERT_EQ(alone.mask[k], sel.mask[k]) << k;
}

TEST(StrokeTransport, AnEdgePixelKeepsOnlyItsSubSamplesThatHit) {
    // A real precompute, 4 sub-samples per pixel: an edge pixel's row holds its misses'
    // weight on their view texel. Brute force: trace the same sub-samples here, subtract
    // 1/spp at each miss's texel, and compare with what averageTransport() kept.
    const Scene scene = test::sphereScene(24, 4, 4, test::diffuse(Rgb(0.7f)));
    const auto t = precomputeInMemory(scene);
    const RayTracer tracer(scene);
    const CubeMap probe(4);
    int checked = 0;
    for (uint32_t p = 0; p < t->pixelCount() && checked < 6; ++p) {
        const float c = t->pixel(p).coverage;
        if (!(c > 0 && c < 1)) continue;
        const int x = int(p % 24), y = int(p / 24);
        std::vector<Rgb> expected(t->row(p).begin(), t->row(p).end());
        std::vector<size_t> missTexels;
        for (int s = 0; s < 4; ++s) {
            const Vec2 pos = subpixelPosition(x, y, s, 4);
            const Vec3 dir = scene.camera.rayDirection(pos.x, pos.y);
            if (tracer.intersect(Ray{scene.camera.eye, dir}).valid) continue;
            missTexels.push_back(probe.texelIndexOf(dir));
            expected[missTexels.back()] -= Rgb(0.25f);
        }
        const std::vector<uint32_t> one{p};
        const bool oneTexel = std::all_of(missTexels.begin(), missTexels.end(), [&](size_t j) { return j == missTexels[0]; });
        StrokeTransport st;
        try {
            st = averageTransport(*t, one, 4, {}, &scene.camera);
        } catch (const Error& e) {
            // Its corners straddle light texels: dropped, as documented, so nothing is left.
            EXPECT_NE(std::string(e.what()).find("1 are edge pixels"), std::string::npos) << e.what();
            continue;
        }
        ASSERT_TRUE(oneTexel) << "pixel " << p << " kept though its misses saw several texels";
        ASSERT_EQ(st.pixels, one);
        EXPECT_FLOAT_EQ(float(st.coverage), c);
        for (size_t j = 0; j < expected.size(); ++j)
            ASSERT_NEAR(st.rows[j].r, std::max(0.0f, expected[j].r) / c, 1e-6f) << "pixel " << p << " texel " << j;
        ++checked;
    }
    EXPECT_GT(checked, 2) << "too few edge pixels inside one light texel to test";
}

}  // namespace
}  // namespace envy
