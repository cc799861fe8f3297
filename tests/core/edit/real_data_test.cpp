// Selection and edits on real data: the Stanford bunny on a ground plane under Blender's
// "city" HDRI (a hard sun 47.6° up), with the transport ray traced by the precompute.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <optional>

#include "core/edit/blur.h"
#include "core/edit/edits.h"
#include "core/edit/fill_in.h"
#include "core/edit/selection.h"
#include "core/envmap/envmap_io.h"
#include "core/scene/primitives.h"
#include "core/scene/scene_loader.h"
#include "core/transport/precompute.h"
#include "core/transport/render_exact.h"

namespace envy {
namespace {

struct BunnyUnderCity {
    Scene scene;
    std::unique_ptr<InMemoryTransport> transport;
    CubeMap env;
    StrokeSet strokes;
    Vec3 sun;
};

/// Builds the scene (64² pixels, light 6·16², one sample per pixel) or says why not.
std::optional<BunnyUnderCity> load() {
    const std::string dir = ENVY_SAMPLES_DIR;
    const std::string mesh = dir + "/meshes/bunny00.off", hdri = dir + "/hdri/city.exr";
    if (!std::filesystem::exists(mesh) || !std::filesystem::exists(hdri)) return std::nullopt;
    BunnyUnderCity b;
    const MeshData m = readMesh(mesh);
    Material white;
    white.kd = Rgb(0.6f);
    white.ks = Rgb(0.2f);
    white.exponent = 100;
    addMesh(b.scene, "bunny", m.positions, m.triangles, {},
            glm::translate(glm::mat4(1), glm::vec3(0, 0.4945f, 0)) * fitTransform(m.positions, 1.0f), white);
    Material ground;
    ground.kd = Rgb(0.5f);
    addShape(b.scene, "ground", makePlane(8.0f), glm::mat4(1), ground);
    b.scene.camera.eye = Vec3(0, 0.95f, 3.2f);
    b.scene.camera.target = Vec3(0, 0.42f, 0);
    b.scene.camera.fovYDeg = 30;
    b.scene.camera.width = b.scene.camera.height = 64;
    b.scene.transport.lightFaceRes = 16;
    b.scene.transport.samplesPerPixel = 1;
    b.transport = precomputeInMemory(b.scene);
    b.env = loadEnvMap(hdri, 32);
    b.sun = b.env.brightestDirection();
    // The bunny's shadow: its middle projected along the sun onto the ground; the out
    // stroke on lit ground to the side.
    const Vec3 c(0, 0.45f, 0);
    const Vec3 shadow = c - b.sun * (c.y / b.sun.y);
    Vec2 in, out;
    b.scene.camera.project(shadow, &in);
    b.scene.camera.project(shadow + Vec3(-0.9f, 0, 0.4f), &out);
    b.strokes.in = {Stroke{{in}, 2.0f}};
    b.strokes.out = {Stroke{{out}, 2.0f}};
    return b;
}

TEST(RealData, BunnyShadowSelectsTheSunAndEditsKeepTheirPromises) {
    auto b = load();
    if (!b)
        GTEST_SKIP() << "sample data missing under " << ENVY_SAMPLES_DIR << " (run scripts/fetch-samples.sh)";
    SelectOptions o;
    o.meanAlbedo = b->scene.meanAlbedo();
    const Selection sel = selectFeature(b->env, *b->transport, b->strokes, o);
    EXPECT_EQ(sel.layers.context->kind, FeatureKind::Shadow);
    // The sun is what the bunny blocks at its shadow.
    EXPECT_EQ(sel.mask[b->env.texelIndexOf(b->sun)], Rgb(1));
    for (size_t k = 0; k < b->env.texelCount(); ++k)
        for (int c = 0; c < 3; ++c)
            ASSERT_EQ(sel.layers.foreground[k][c] + sel.layers.background[k][c], b->env[k][c]);

    // Contrast keeps the out stroke's rendered mean, measured by the exact renderer.
    const auto outPx = rasterizeGroup(b->strokes, "out", 64, 64);
    const auto inPx = rasterizeGroup(b->strokes, "in", 64, 64);
    auto mean = [&](const CubeMap& map, const std::vector<uint32_t>& px) {
        const std::vector<Rgb> v = renderExactRows(*b->transport, lightForTransport(map, 16), px);
        glm::dvec3 s(0);
        for (const Rgb& x : v) s += glm::dvec3(x);
        return Rgb(s / double(v.size()));
    };
    const Rgb before = mean(b->env, outPx), shadowBefore = mean(b->env, inPx);
    // A deeper shadow (within the contrast bound) and no shadow at all.
    const Rgb bound = adjustContrast(sel.layers, Rgb(1)).alphaBound;
    const float up = std::min(1.5f, 0.9f * std::min({bound.r, bound.g, bound.b}));
    ASSERT_GT(up, 1.0f);
    const ContrastResult deeper = adjustContrast(sel.layers, Rgb(up));
    const ContrastResult removed = adjustContrast(sel.layers, Rgb(0));
    EXPECT_FALSE(deeper.clamped);
    for (const ContrastResult* r : {&deeper, &removed}) {
        const Rgb after = mean(r->layers.sum(), outPx);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(after[c], before[c], 1e-4f * before[c]);
    }
    // α = 0 removes the shadow: the in stroke is no longer darker than the out stroke.
    const Rgb shadowAfter = mean(removed.layers.sum(), inPx);
    EXPECT_LT(luminance(shadowBefore), 0.8f * luminance(before));
    EXPECT_GT(luminance(shadowAfter), 0.9f * luminance(before));

    // Fill-in and blur keep their invariants on real data.
    const Layers filled = fillIn(sel.layers, sel.mask);
    for (size_t k = 0; k < b->env.texelCount(); ++k)
        for (int c = 0; c < 3; ++c)
            ASSERT_EQ(filled.foreground[k][c] + filled.background[k][c], b->env[k][c]);
    const Layers blurred = blurLayer(filled, 200);
    const Rgb e0 = filled.foreground.integral(), e1 = blurred.foreground.integral();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(e1[c], e0[c], 1e-5f * e0[c]);
}

}  // namespace
}  // namespace envy
