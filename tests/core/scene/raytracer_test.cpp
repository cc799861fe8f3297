// Embree ray tracing against analytic spheres and planes; occlusion paths agree.
#include "core/scene/raytracer.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <random>
#include <vector>

#include "core/scene/primitives.h"
#include "core/util/error.h"

namespace envy {
namespace {

Vec3 randomUnit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    return glm::normalize(Vec3(g(rng), g(rng), g(rng)));
}

/// Distance along a unit ray from \p o to a sphere (centre c, radius r); −1 if missed.
double analyticSphere(const DVec3& o, const DVec3& d, const DVec3& c, double r) {
    const DVec3 oc = o - c;
    const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - r * r);
    if (disc < 0) return -1;
    const double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
    return t0 > 0 ? t0 : (t1 > 0 ? t1 : -1);
}

TEST(RayTracer, HitsSphereAtAnalyticDistance) {
    const Vec3 centre(0.5f, -0.2f, 0.3f);
    const float radius = 1.3f;
    const int segments = 512;
    Scene s;
    addShape(s, "ball", makeSphere(radius, segments), glm::translate(glm::mat4(1.0f), centre), Material{});
    RayTracer rt(s);
    // The tessellation sits inside the sphere by at most the sagitta of a stack,
    // r(1 − cos(π/stacks)), which rays at up to ~60° incidence see doubled.
    const double tol = 2.5 * radius * (1 - std::cos(kPiD / (segments / 2)));
    std::mt19937 rng(11);
    for (int k = 0; k < 2000; ++k) {
        const Vec3 o = centre + 4.0f * randomUnit(rng);
        const Vec3 aim = centre + 0.8f * radius * randomUnit(rng) *
                                      std::cbrt(std::uniform_real_distribution<float>(0, 1)(rng));
        const Vec3 d = glm::normalize(aim - o);
        const Hit h = rt.intersect({o, d});
        const double t = analyticSphere(o, d, centre, radius);
        ASSERT_TRUE(h.valid);
        ASSERT_GT(t, 0);
        EXPECT_NEAR(h.t, t, tol + 1e-5 * t);
        EXPECT_NEAR(glm::distance(h.position, o + h.t * d), 0.0f, 1e-4f);
        const Vec3 analyticN = glm::normalize(h.position - centre);
        EXPECT_GT(glm::dot(h.shadingNormal, analyticN), 1 - 1e-4f);
        EXPECT_GT(glm::dot(h.geometricNormal, analyticN), 1 - 1e-3f);
        EXPECT_LT(glm::dot(h.geometricNormal, d), 0.0f);
        EXPECT_NEAR(glm::length(h.shadingNormal), 1.0f, 1e-5f);
    }
}

TEST(RayTracer, NormalsFaceTheRayOriginFromInside) {
    Scene s;
    addShape(s, "ball", makeSphere(1.0f, 128), glm::mat4(1.0f), Material{});
    RayTracer rt(s);
    std::mt19937 rng(5);
    for (int k = 0; k < 200; ++k) {
        const Vec3 d = randomUnit(rng);
        const Hit h = rt.intersect({Vec3(0), d});
        ASSERT_TRUE(h.valid);
        EXPECT_NEAR(h.t, 1.0f, 1e-3f);
        EXPECT_GT(glm::dot(h.shadingNormal, -d), 0.999f);
        EXPECT_GT(glm::dot(h.geometricNormal, -d), 0.99f);
    }
}

TEST(RayTracer, HitsPlaneAtAnalyticPointFromBothSides) {
    Scene s;
    Material m;
    m.kd = Rgb(0.25f);
    addShape(s, "other", makeSphere(0.1f, 8), glm::translate(glm::mat4(1.0f), Vec3(0, 5, 0)), Material{});
    addShape(s, "ground", makePlane(10), glm::translate(glm::mat4(1.0f), Vec3(0, -0.5f, 0)), m);
    RayTracer rt(s);
    const Vec3 o(0.3f, 2.0f, 0.1f), d = glm::normalize(Vec3(0.2f, -1.0f, 0.3f));
    const Hit h = rt.intersect({o, d});
    ASSERT_TRUE(h.valid);
    const float t = (o.y + 0.5f) / -d.y;
    EXPECT_NEAR(h.t, t, 1e-5f);
    EXPECT_NEAR(glm::distance(h.position, o + t * d), 0.0f, 1e-5f);
    EXPECT_NEAR(h.position.y, -0.5f, 1e-6f);
    EXPECT_EQ(h.material, 1u);
    EXPECT_GE(h.triangle, s.objects[1].firstTriangle);
    EXPECT_NEAR(glm::distance(h.shadingNormal, Vec3(0, 1, 0)), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::distance(h.geometricNormal, Vec3(0, 1, 0)), 0.0f, 1e-6f);

    const Hit below = rt.intersect({Vec3(1, -3, 2), Vec3(0, 1, 0)});
    ASSERT_TRUE(below.valid);
    EXPECT_NEAR(below.t, 2.5f, 1e-6f);
    EXPECT_NEAR(glm::distance(below.shadingNormal, Vec3(0, -1, 0)), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::distance(below.geometricNormal, Vec3(0, -1, 0)), 0.0f, 1e-6f);

    EXPECT_FALSE(rt.intersect({Vec3(6, 1, 0), Vec3(0, -1, 0)}).valid);  // beyond the edge
    EXPECT_FALSE(rt.intersect({o, -d}).valid);
    // tnear / tfar bound the segment.
    EXPECT_FALSE(rt.intersect({o, d, 0.0f, 0.9f * t}).valid);
    EXPECT_FALSE(rt.intersect({o, d, 1.1f * t}).valid);
    EXPECT_TRUE(rt.occluded({o, d, 0.0f, 1.1f * t}));
    EXPECT_FALSE(rt.occluded({o, d, 0.0f, 0.9f * t}));
}

/// Sphere on a plane with a second sphere: rays from points on and above the surfaces.
Scene clutter() {
    Scene s;
    addShape(s, "ground", makePlane(6), glm::mat4(1.0f), Material{});
    addShape(s, "a", makeSphere(0.6f, 24), glm::translate(glm::mat4(1.0f), Vec3(0, 0.6f, 0)), Material{});
    addShape(s, "b", makeSphere(0.3f, 16), glm::translate(glm::mat4(1.0f), Vec3(1.0f, 0.9f, 0.4f)),
             Material{});
    return s;
}

std::vector<Ray> randomRays(size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-2.5f, 2.5f), h(0.01f, 2.0f), len(0.1f, 6.0f);
    std::vector<Ray> rays(n);
    for (Ray& r : rays) {
        r.origin = Vec3(u(rng), h(rng), u(rng));
        r.direction = randomUnit(rng);
        r.tnear = 1e-4f;
        r.tfar = (rng() & 3) ? len(rng) : 1e30f;
    }
    return rays;
}

TEST(RayTracer, OcclusionAgreesAcrossSingleStreamAndIntersect) {
    const Scene s = clutter();
    RayTracer rt(s);
    // More rays than one internal chunk, so the chunking is exercised.
    const std::vector<Ray> rays = randomRays(20011, 17);
    std::vector<uint8_t> coherent(rays.size(), 7), incoherent(rays.size(), 7);
    rt.occludedStream(rays, coherent);
    rt.occludedStream(rays, incoherent, StreamHint::Incoherent);
    size_t blocked = 0, disagreeHit = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        const bool single = rt.occluded(rays[i]);
        ASSERT_EQ(coherent[i], single ? 1 : 0) << i;
        ASSERT_EQ(incoherent[i], single ? 1 : 0) << i;
        const Hit h = rt.intersect(rays[i]);
        // A hit exactly at tfar can fall either way in float; count, don't assert each.
        if (h.valid != single) ++disagreeHit;
        blocked += single;
    }
    EXPECT_LE(disagreeHit, 2u);
    // The set-up is meant to have both outcomes in quantity.
    EXPECT_GT(blocked, rays.size() / 5);
    EXPECT_LT(blocked, rays.size() * 4 / 5);
}

TEST(RayTracer, QueriesAreThreadSafe) {
    const Scene s = clutter();
    RayTracer rt(s);
    const std::vector<Ray> rays = randomRays(40000, 23);
    std::vector<uint8_t> serial(rays.size());
    std::vector<float> serialT(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) {
        serial[i] = rt.occluded(rays[i]);
        serialT[i] = rt.intersect(rays[i]).t;
    }
    std::vector<uint8_t> par(rays.size());
    std::vector<float> parT(rays.size());
    tbb::parallel_for(size_t(0), rays.size() / 1000, [&](size_t b) {
        const std::span<const Ray> chunk(rays.data() + b * 1000, 1000);
        rt.occludedStream(chunk, std::span<uint8_t>(par.data() + b * 1000, 1000));
        for (size_t i = b * 1000; i < (b + 1) * 1000; ++i) parT[i] = rt.intersect(rays[i]).t;
    });
    EXPECT_EQ(par, serial);
    EXPECT_EQ(parT, serialT);
}

TEST(RayTracer, EmptySceneAndBadSpans) {
    Scene s;
    RayTracer rt(s);
    EXPECT_FALSE(rt.intersect({Vec3(0), Vec3(0, 0, 1)}).valid);
    EXPECT_FALSE(rt.occluded({Vec3(0), Vec3(0, 0, 1)}));
    std::vector<Ray> rays(3, Ray{Vec3(0), Vec3(1, 0, 0)});
    std::vector<uint8_t> out(3, 9);
    rt.occludedStream(rays, out);
    EXPECT_EQ(out, std::vector<uint8_t>(3, 0));
    std::vector<uint8_t> small(2);
    try {
        rt.occludedStream(rays, small);
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "RayTracer::occludedStream: output span holds 2 for 3 rays");
    }
    rt.occludedStream({}, {});
}

}  // namespace
}  // namespace envy
