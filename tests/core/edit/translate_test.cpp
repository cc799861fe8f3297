// §3.2 stroke-driven translation of highlights and shadows.
#include "core/edit/translate.h"

#include <gtest/gtest.h>

#include "core/edit/selection.h"
#include "core/scene/primitives.h"
#include "core/util/error.h"
#include "tests/core/edit/toy_scene.h"

namespace envy {
namespace {

using test::dab;

TEST(TranslateHighlight, MovesTheRenderedPeakToTheTarget) {
    const int size = 48, light = 16, edit = 32;
    auto t = test::sphereScene(size, light, test::ToyMaterial{0.2f, 0.7f, 80.0f}, 2);
    const Vec3 sun = glm::normalize(Vec3(0.3f, 0.4f, 1.0f));
    const CubeMap env = test::sunMap(edit, sun, 5.0f, Rgb(300), Rgb(0.3f));
    const Vec2 highlight = test::spherePixelOf(glm::normalize(sun + Vec3(0, 0, 1)), size);
    StrokeSet s;
    s.in = {dab(highlight, 1.5f)};
    s.out = {dab(test::spherePixelOf(glm::normalize(Vec3(-0.6f, -0.2f, 0.7f)), size), 2.0f)};
    SelectOptions o;
    o.meanAlbedo = 0.9f;
    const Selection sel = selectFeature(env, *t, s, o);
    for (const Vec3& targetNormal :
         {glm::normalize(Vec3(-0.4f, 0.2f, 0.9f)), glm::normalize(Vec3(0.1f, -0.45f, 0.88f))}) {
        const Vec2 target = test::spherePixelOf(targetNormal, size);
        s.reference = {dab(highlight, 1.5f)};
        s.target = {dab(target, 1.5f)};
        const TranslationResult r = translateHighlight(sel.layers, *t, s);
        // ω_t is the target's mirror direction; the rotation takes ω_r there.
        EXPECT_GT(glm::dot(r.rotation * r.from, r.to), 0.9999f);
        const ImageRgb img = test::renderToy(*t, r.layers.sum());
        size_t best = 0;
        for (size_t p = 0; p < img.pixels.size(); ++p)
            if (t->pixel(uint32_t(p)).hit && luminance(img.pixels[p]) > luminance(img.pixels[best])) best = p;
        const Vec2 peak(float(best % size) + 0.5f, float(best / size) + 0.5f);
        EXPECT_LT(glm::length(peak - target), 2.5f) << "peak at " << peak.x << "," << peak.y;
        EXPECT_NEAR(r.layers.foreground.integral().r, sel.layers.foreground.integral().r,
                    1e-5f * sel.layers.foreground.integral().r);
    }
}

/// Ground y = 0 and a sphere occluder, both as meshes for the ray tracer, with the
/// analytic ground transport of the same geometry.
struct ShadowScene {
    Vec3 centre{0, 0.5f, 0};
    float radius = 0.3f;
    int size = 40;
    Scene scene;
    std::unique_ptr<RayTracer> tracer;
    std::unique_ptr<InMemoryTransport> t;
    ShadowScene() {
        Material m;
        m.kd = Rgb(0.6f);
        addShape(scene, "ground", makePlane(2.0f), glm::mat4(1), m);
        addShape(scene, "ball", makeSphere(radius, 48), composeTransform(Vec3(1), Vec3(0), centre), m);
        tracer = std::make_unique<RayTracer>(scene);
        t = test::groundScene(size, 8, centre, radius);
    }
    Vec2 pixelOf(const Vec3& p) const { return test::groundPixelOf(p.x, p.z, size); }
    Vec3 shadowOf(const Vec3& sun) const { return centre - sun * (centre.y / sun.y); }
};

TEST(TranslateShadow, MovesTheShadowToTheTarget) {
    ShadowScene sc;
    const Vec3 sun = glm::normalize(Vec3(0.4f, 1.0f, 0.2f));
    const CubeMap env = test::sunMap(16, sun, 8.0f, Rgb(150), Rgb(1));
    const Vec3 shadow = sc.shadowOf(sun);
    StrokeSet s;
    s.in = {dab(sc.pixelOf(shadow), 1.5f)};
    s.out = {dab(sc.pixelOf(shadow + Vec3(-0.5f, 0, 0.45f)), 2.0f)};
    SelectOptions o;
    o.meanAlbedo = 0.6f;
    const Selection sel = selectFeature(env, *sc.t, s, o);
    ASSERT_EQ(sel.layers.context->kind, FeatureKind::Shadow);
    const Vec3 goal(0.35f, 0, 0.25f);
    s.reference = {dab(sc.pixelOf(shadow), 2.0f)};
    s.target = {dab(sc.pixelOf(goal), 2.0f)};
    const TranslationResult r = translateShadow(sel.layers, *sc.t, *sc.tracer, s);
    EXPECT_GT(r.occluderHits, 0u);
    EXPECT_LT(glm::length(r.pivot - sc.centre), 0.5f * sc.radius);  // inside the occluder
    EXPECT_GT(r.targetOccluded, 0.5f);
    // The new shadow covers the target and its centroid has moved to it.
    const ImageRgb before = test::renderToy(*sc.t, sel.layers.sum());
    const ImageRgb img = test::renderToy(*sc.t, r.layers.sum());
    auto shadowCentroid = [&](const ImageRgb& im) {
        float lo = 1e30f, hi = 0;
        for (const Rgb& p : im.pixels) lo = std::min(lo, luminance(p)), hi = std::max(hi, luminance(p));
        Vec2 c(0);
        float count = 0;
        for (size_t p = 0; p < im.pixels.size(); ++p)
            if (luminance(im.pixels[p]) < lo + 0.3f * (hi - lo)) {
                c += Vec2(float(p % sc.size) + 0.5f, float(p / sc.size) + 0.5f);
                ++count;
            }
        return c / count;
    };
    const Vec2 goalPx = sc.pixelOf(goal);
    const uint32_t goalPixel = uint32_t(goalPx.y) * uint32_t(sc.size) + uint32_t(goalPx.x);
    const float lit = luminance(test::meanOver(img, rasterizeGroup(s, "out", sc.size, sc.size)));
    EXPECT_LT(luminance(img.pixels[goalPixel]), 0.3f * lit);     // the target is in shadow
    EXPECT_GT(luminance(before.pixels[goalPixel]), 0.7f * lit);  // it was lit before
    const float moved = glm::length(shadowCentroid(img) - goalPx);
    EXPECT_LT(moved, 2.5f);  // pixels
    EXPECT_GT(glm::length(shadowCentroid(before) - goalPx), 8.0f);
}

TEST(TranslateShadow, ReportsImpossibleTargetsAndMissingShadows) {
    ShadowScene sc;
    const Vec3 sun = glm::normalize(Vec3(0.4f, 1.0f, 0.2f));
    const CubeMap env = test::sunMap(16, sun, 8.0f, Rgb(150), Rgb(1));
    const Vec3 shadow = sc.shadowOf(sun);
    StrokeSet s;
    s.in = {dab(sc.pixelOf(shadow), 1.5f)};
    s.out = {dab(sc.pixelOf(shadow + Vec3(-0.5f, 0, 0.45f)), 2.0f)};
    SelectOptions o;
    o.meanAlbedo = 0.6f;
    const Selection sel = selectFeature(env, *sc.t, s, o);
    auto message = [&](const StrokeSet& strokes, const InMemoryTransport& t) -> std::string {
        try {
            translateShadow(sel.layers, t, *sc.tracer, strokes);
        } catch (const Error& e) {
            return e.what();
        }
        return "(no error)";
    };
    // A reference stroke on lit ground: the light reaches it, there is no occluder.
    s.reference = {dab(sc.pixelOf(Vec3(-0.7f, 0, -0.7f)), 1.5f)};
    s.target = {dab(sc.pixelOf(Vec3(0.2f, 0, 0.2f)), 1.5f)};
    EXPECT_NE(message(s, *sc.t).find("not in a shadow"), std::string::npos);
    // A target on the underside of the ball: its surface faces away from any light that
    // could put the ball's shadow there.
    s.reference = {dab(sc.pixelOf(shadow), 1.5f)};
    const Vec2 tp = sc.pixelOf(Vec3(-0.6f, 0, -0.6f));
    s.target = {dab(tp, 1.0f)};
    auto under = test::groundScene(sc.size, 8, sc.centre, sc.radius);
    for (uint32_t p : rasterizeGroup(s, "target", sc.size, sc.size)) {
        under->pixelMut(p).position = sc.centre - Vec3(0, sc.radius, 0);
        under->pixelMut(p).normal = Vec3(0, -1, 0);
    }
    EXPECT_NE(message(s, *under).find("impossible target"), std::string::npos);
    // A target that sees only the environment.
    for (uint32_t p : rasterizeGroup(s, "target", sc.size, sc.size)) under->pixelMut(p).hit = false;
    EXPECT_NE(message(s, *under).find("impossible target: none of the"),
              std::string::npos);
}

}  // namespace
}  // namespace envy
