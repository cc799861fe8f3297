// The whole precompute on tiny scenes: white furnace, light orientation, shadows, misses.
#include "core/transport/precompute.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/transport/render_exact.h"
#include "transport_test_util.h"

namespace envy {
namespace {

using test::diffuse;
using test::sphereScene;

/// A black map but for the texels within \p degrees of \p dir, set to \p value.
CubeMap patchMap(int faceRes, const Vec3& dir, float degrees, float value) {
    CubeMap m(faceRes);
    const float c = std::cos(glm::radians(degrees));
    for (size_t k = 0; k < m.texelCount(); ++k)
        if (glm::dot(m.direction(k), glm::normalize(dir)) >= c) m[k] = Rgb(value);
    return m;
}

// Constant L = 1 around a convex diffuse sphere with nothing else: every sub-sample that
// hits sees the whole upper hemisphere unoccluded, so B = albedo there and 1 where it
// misses; a pixel on the silhouette is the mix by coverage.
TEST(Precompute, WhiteFurnaceSphere) {
    for (int n : {4, 8}) {
        const Rgb albedo(0.3f, 0.6f, 0.9f);
        const Scene scene = sphereScene(16, n, 4, diffuse(albedo));
        const auto t = precomputeInMemory(scene);
        const ImageRgb img = renderExact(*t, CubeMap(n, Rgb(1.0f)));
        int full = 0, empty = 0;
        for (uint32_t p = 0; p < t->pixelCount(); ++p) {
            const float cov = t->pixel(p).coverage;
            const Rgb expect = cov * albedo + (1.0f - cov) * Rgb(1.0f);
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(img.pixels[p][c], expect[c], 0.01f * expect[c]) << "pixel " << p;
            full += cov == 1.0f;
            empty += cov == 0.0f;
        }
        EXPECT_GT(full, 60);   // the sphere covers the middle of the image
        EXPECT_GT(empty, 20);  // and the corners see the map
    }
}

struct PatchCase {
    Vec3 dir;
    const char* name;
};

// A small bright patch lights the side of the sphere facing it; the opposite side gets
// exactly nothing (it is below every lit texel's horizon).
TEST(Precompute, LightComesFromWhereThePatchIs) {
    const int n = 8;
    const Scene scene = sphereScene(16, n, 1, diffuse(Rgb(0.8f)));
    const auto t = precomputeInMemory(scene);
    for (const PatchCase& pc :
         {PatchCase{{1, 0, 0}, "+X"}, PatchCase{{0, 1, 0}, "+Y"}, PatchCase{{0, 0, -1}, "-Z"}}) {
        const ImageRgb img = renderExact(*t, patchMap(n, pc.dir, 20, 50.0f));
        double toward = 0, away = 0;
        int towardCount = 0, awayCount = 0;
        for (uint32_t p = 0; p < t->pixelCount(); ++p) {
            const PixelSample& s = t->pixel(p);
            if (s.coverage < 1.0f) continue;
            const float facing = glm::dot(s.normal, glm::normalize(pc.dir));
            if (facing > 0.5f) {
                toward += img.pixels[p].g;
                ++towardCount;
            } else if (facing < -0.5f) {
                EXPECT_EQ(img.pixels[p].g, 0.0f) << pc.name << " pixel " << p;
                away += img.pixels[p].g;
                ++awayCount;
            }
        }
        if (towardCount > 0) EXPECT_GT(toward / towardCount, 1.0) << pc.name;
        EXPECT_EQ(away, 0.0) << pc.name;
        EXPECT_GT(towardCount + awayCount, 10) << pc.name;
        // Screen-space check independent of the stored normals: +X lights the right half,
        // +Y the top half of the disc.
        if (pc.dir.x > 0 || pc.dir.y > 0) {
            double a = 0, b = 0;
            for (int y = 0; y < 16; ++y)
                for (int x = 0; x < 16; ++x) {
                    const bool first = pc.dir.x > 0 ? x >= 8 : y < 8;
                    (first ? a : b) += img.at(x, y).g * (t->pixel(uint32_t(y * 16 + x)).coverage == 1.0f);
                }
            EXPECT_GT(a, 5 * b + 1e-3) << pc.name;
        }
    }
    // −Z is behind the sphere: the camera looks at it past the sphere, so the background
    // straight ahead is the patch itself, while the sphere's front is dark.
    const ImageRgb img = renderExact(*t, patchMap(n, {0, 0, -1}, 30, 50.0f));
    EXPECT_EQ(img.at(8, 8), Rgb(0.0f));
    EXPECT_FALSE(t->pixel(8 * 16).hit);
    EXPECT_FLOAT_EQ(img.at(0, 8).g, 50.0f);  // 19° off the view axis: inside the patch
}

// Sphere over a ground plane, light straight above: the ground under the sphere is in
// shadow, the ground away from it is lit by the full patch.
TEST(Precompute, SphereCastsAShadowOnTheGround) {
    const int n = 8;
    const Scene scene = sphereScene(24, n, 1, diffuse(Rgb(0.8f)), true, diffuse(Rgb(0.5f)));
    const auto t = precomputeInMemory(scene);
    const ImageRgb img = renderExact(*t, patchMap(n, {0, 1, 0}, 15, 10.0f));
    int shadowed = 0, lit = 0;
    for (uint32_t p = 0; p < t->pixelCount(); ++p) {
        const PixelSample& s = t->pixel(p);
        if (!s.hit || s.coverage < 1.0f || s.normal.y < 0.99f || s.position.y > -0.99f)
            continue;  // ground only
        const float r = std::hypot(s.position.x, s.position.z);
        if (r < 0.6f) {
            EXPECT_LT(img.pixels[p].g, 1e-3f) << "pixel " << p << " under the sphere";
            ++shadowed;
        } else if (r > 2.0f) {
            EXPECT_GT(img.pixels[p].g, 0.05f) << "pixel " << p << " in the open";
            ++lit;
        }
    }
    EXPECT_GT(shadowed, 3);
    EXPECT_GT(lit, 20);
}

// With nothing in the scene every sub-sample misses: the row is 1/spp on the texel of each
// sub-sample's view direction, so B is the mean of L over those texels.
TEST(Precompute, MissesRenderTheMap) {
    Scene scene = sphereScene(12, 4, 4, diffuse(Rgb(0.5f)));
    scene.positions.clear();
    scene.normals.clear();
    scene.triangles.clear();
    scene.triangleMaterial.clear();
    scene.objects.clear();
    const auto t = precomputeInMemory(scene);
    CubeMap map(4);
    for (size_t k = 0; k < map.texelCount(); ++k) map[k] = Rgb(float(k), float(k % 7), 1.0f + float(k % 3));
    const ImageRgb img = renderExact(*t, map);
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 12; ++x) {
            Rgb expect(0);
            for (int s = 0; s < 4; ++s) {
                const Vec2 pos = subpixelPosition(x, y, s, 4);
                expect += map.sampleNearest(scene.camera.rayDirection(pos.x, pos.y)) * 0.25f;
            }
            const uint32_t p = uint32_t(y * 12 + x);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.pixels[p][c], expect[c], 1e-4f * (1 + expect[c]));
            const PixelSample& ps = t->pixel(p);
            EXPECT_FALSE(ps.hit);
            EXPECT_EQ(ps.coverage, 0.0f);
            const Vec3 centre = scene.camera.rayDirection(float(x) + 0.5f, float(y) + 0.5f);
            EXPECT_NEAR(glm::dot(ps.viewDir, centre), 1.0f, 1e-6f);
        }
}

TEST(Precompute, SubpixelPositionsAreStratifiedAndDeterministic) {
    for (int s = 0; s < 9; ++s) {
        const Vec2 p = subpixelPosition(5, 7, s, 9);
        EXPECT_GE(p.x, 5.0f + float(s % 3) / 3.0f);
        EXPECT_LT(p.x, 5.0f + float(s % 3 + 1) / 3.0f);
        EXPECT_GE(p.y, 7.0f + float(s / 3) / 3.0f);
        EXPECT_LT(p.y, 7.0f + float(s / 3 + 1) / 3.0f);
        EXPECT_EQ(p, subpixelPosition(5, 7, s, 9));
    }
    EXPECT_NE(subpixelPosition(5, 7, 0, 9), subpixelPosition(6, 7, 0, 9) - Vec2(1, 0));
    EXPECT_EQ(subpixelPosition(2, 3, 0, 1), Vec2(2.5f, 3.5f));
}

TEST(Precompute, DeterministicAndReportsRays) {
    const Scene scene = sphereScene(8, 4, 4, test::phong(Rgb(0.3f), Rgb(0.4f), 40), true);
    PrecomputeStats a, b;
    const auto t1 = precomputeInMemory(scene, {}, &a);
    const auto t2 = precomputeInMemory(scene, {}, &b);
    for (uint32_t p = 0; p < t1->pixelCount(); ++p) {
        const auto r1 = t1->row(p), r2 = t2->row(p);
        ASSERT_TRUE(std::equal(r1.begin(), r1.end(), r2.begin())) << "pixel " << p;
    }
    EXPECT_EQ(a.occlusionRays, b.occlusionRays);
    EXPECT_GT(a.occlusionRays, 0u);
    EXPECT_EQ(a.primaryRays, 8u * 8u * 5u);  // 4 sub-samples and the centre
    EXPECT_EQ(t1->key(), transportKey(scene));
}

TEST(Precompute, CancellationStops) {
    const Scene scene = sphereScene(16, 4, 1, diffuse(Rgb(0.5f)));
    int calls = 0;
    EXPECT_THROW(precomputeInMemory(scene, [&](double) { return ++calls < 3; }), Cancelled);
}

TEST(Precompute, RejectsUnusableSettings) {
    Scene scene = sphereScene(8, 4, 8, diffuse(Rgb(0.5f)));
    scene.path = "bunny.scene.json";
    try {
        precomputeInMemory(scene);
        FAIL() << "8 samples per pixel accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), "bunny.scene.json");
        EXPECT_NE(std::string(e.what()).find("samples_per_pixel must be a square number"), std::string::npos);
    }
    scene.transport.samplesPerPixel = 4;
    scene.transport.lightFaceRes = 0;
    EXPECT_THROW(precomputeInMemory(scene), Error);
}

}  // namespace
}  // namespace envy
