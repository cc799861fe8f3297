// Material BRDF closed forms, camera conventions, addMesh transforms and normals, hashing.
#include "core/scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "core/scene/primitives.h"
#include "core/util/error.h"

namespace envy {
namespace {

/// Orthonormal frame around unit \p z.
void frame(const Vec3& z, Vec3* x, Vec3* y) {
    const Vec3 a = std::abs(z.x) < 0.9f ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    *x = glm::normalize(glm::cross(a, z));
    *y = glm::cross(z, *x);
}

/// ∫ f(ω) dω over the sphere, midpoint rule in polar coordinates about \p axis; resolving
/// the polar angle finely near the axis is what a sharp lobe centred there needs.
double integrateSphere(const std::function<double(const Vec3&)>& f, const Vec3& axis, int nTheta, int nPhi) {
    Vec3 x, y;
    frame(axis, &x, &y);
    double sum = 0;
    const double dTheta = kPiD / nTheta, dPhi = 2 * kPiD / nPhi;
    for (int i = 0; i < nTheta; ++i) {
        const double th = (i + 0.5) * dTheta;
        const double st = std::sin(th), ct = std::cos(th);
        double ring = 0;
        for (int j = 0; j < nPhi; ++j) {
            const double ph = (j + 0.5) * dPhi;
            const Vec3 w = float(st * std::cos(ph)) * x + float(st * std::sin(ph)) * y + float(ct) * axis;
            ring += f(w);
        }
        sum += ring * st * dTheta * dPhi;
    }
    return sum;
}

/// Directional albedo of channel \p c: ∫ ρ(ω → wo) max(0, ω·n) dω.
double directionalAlbedo(const Material& m, const Vec3& wo, const Vec3& n, int c, const Vec3& axis,
                         int nTheta) {
    return integrateSphere(
        [&](const Vec3& wi) {
            const float cosT = glm::dot(wi, n);
            return cosT > 0 ? double(m.eval(wi, wo, n)[c]) * cosT : 0.0;
        },
        axis, nTheta, 96);
}

TEST(Material, DiffuseIntegratesToKd) {
    Material m;
    m.kd = Rgb(0.2f, 0.5f, 0.9f);
    const Vec3 n = glm::normalize(Vec3(0.3f, 0.8f, -0.5f));
    const Vec3 wo = glm::normalize(Vec3(-0.6f, 0.5f, 0.2f));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(directionalAlbedo(m, wo, n, c, n, 400), m.kd[c], 2e-4) << c;
    // Lambertian: the same value whatever the directions.
    EXPECT_FLOAT_EQ(m.eval(n, wo, n).g, 0.5f / kPi);
    EXPECT_FLOAT_EQ(m.eval(glm::normalize(n + Vec3(0.1f, 0, 0)), n, n).g, 0.5f / kPi);
}

TEST(Material, PhongLobeIsNormalisedAtNormalIncidence) {
    // At ωo = n the lobe is centred on n and (n+2)/(2π)∫cosⁿθ cosθ dω = 1 exactly, for
    // every exponent: the normalisation Lafortune & Willems chose.
    const Vec3 n = glm::normalize(Vec3(0.1f, 1.0f, 0.2f));
    for (float e : {1.0f, 10.0f, 100.0f, 300.0f, 1000.0f}) {
        Material m;
        m.kd = Rgb(0);
        m.ks = Rgb(0.25f, 0.5f, 1.0f);
        m.exponent = e;
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(directionalAlbedo(m, n, n, c, n, 20000), m.ks[c], 2e-3 * m.ks[c])
                << "n=" << e << " c=" << c;
    }
}

TEST(Material, PhongLobeAtGrazingLosesEnergyBelowHorizonOnly) {
    // Away from normal incidence part of the lobe dips below the horizon and cos θ < 1
    // over the rest, so ∫ρ cos ≤ ks; as the lobe narrows it tends to ks·cos θo.
    const Vec3 n(0, 1, 0);
    const float thetaO = glm::radians(60.0f);
    const Vec3 wo(std::sin(thetaO), std::cos(thetaO), 0);
    const Vec3 r = 2 * glm::dot(n, wo) * n - wo;
    for (float e : {10.0f, 300.0f}) {
        Material m;
        m.kd = Rgb(0);
        m.ks = Rgb(0.8f);
        m.exponent = e;
        const double a = directionalAlbedo(m, wo, n, 0, r, 20000);
        EXPECT_LE(a, 0.8);
        if (e > 100) EXPECT_NEAR(a, 0.8 * std::cos(thetaO), 0.02 * 0.8);
    }
}

TEST(Material, IsReciprocalAndCombinesBothTerms) {
    Material m;
    m.kd = Rgb(0.3f);
    m.ks = Rgb(0.4f, 0.2f, 0.1f);
    m.exponent = 20;
    std::mt19937 rng(7);
    std::normal_distribution<float> g;
    for (int k = 0; k < 200; ++k) {
        const Vec3 n = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
        const Vec3 a = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
        const Vec3 b = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
        const Rgb ab = m.eval(a, b, n), ba = m.eval(b, a, n);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(ab[c], ba[c], 1e-4f * (1 + ab[c]));
        // Independent form: kd/π + ks (n+2)/(2π) max(0, cos α)ⁿ.
        const Vec3 refl = glm::reflect(-b, n);
        const float cosA = std::max(0.0f, glm::dot(a, refl));
        const Rgb expect = m.kd / kPi + m.ks * (22.0f / (2 * kPi)) * std::pow(cosA, 20.0f);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(ab[c], expect[c], 1e-4f * (1 + expect[c]));
    }
}

TEST(Material, AlbedoIsMeanOfKdPlusKs) {
    Material m;
    m.kd = Rgb(0.1f, 0.2f, 0.3f);
    m.ks = Rgb(0.3f, 0.2f, 0.1f);
    EXPECT_FLOAT_EQ(m.albedo(), 0.4f);
}

Camera testCamera() {
    Camera c;
    c.eye = Vec3(1.5f, 2.0f, 4.0f);
    c.target = Vec3(0.2f, 0.4f, -0.3f);
    c.up = Vec3(0.1f, 1.0f, 0.0f);
    c.fovYDeg = 40;
    c.width = 320;
    c.height = 200;
    return c;
}

TEST(Camera, TargetProjectsToImageCentre) {
    const Camera c = testCamera();
    Vec2 px;
    ASSERT_TRUE(c.project(c.target, &px));
    EXPECT_NEAR(px.x, 160.0f, 1e-3f);
    EXPECT_NEAR(px.y, 100.0f, 1e-3f);
    // And the centre ray looks at the target.
    const Vec3 d = c.rayDirection(160.0f, 100.0f);
    EXPECT_NEAR(glm::dot(d, glm::normalize(c.target - c.eye)), 1.0f, 1e-6f);
}

TEST(Camera, ProjectInvertsRayDirection) {
    const Camera c = testCamera();
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> ux(0, 320), uy(0, 200), ud(0.5f, 20.0f);
    for (int k = 0; k < 500; ++k) {
        const Vec2 p(ux(rng), uy(rng));
        const Vec3 world = c.eye + ud(rng) * c.rayDirection(p.x, p.y);
        Vec2 q;
        ASSERT_TRUE(c.project(world, &q));
        EXPECT_NEAR(q.x, p.x, 2e-3f);
        EXPECT_NEAR(q.y, p.y, 2e-3f);
    }
    EXPECT_FALSE(c.project(c.eye - (c.target - c.eye), nullptr));
}

TEST(Camera, FollowsTheHeaderConvention) {
    // Pixel (0,0) is top-left: up in the world is up in the image, right is right.
    Camera c;
    c.eye = Vec3(0, 0, 5);
    c.target = Vec3(0, 0, 0);
    c.up = Vec3(0, 1, 0);
    c.fovYDeg = 90;
    c.width = 200;
    c.height = 100;
    // Top-left corner of the image plane: forward + (−1)·tan45·aspect·right − (−1)·tan45·up.
    const Vec3 corner = c.rayDirection(0, 0);
    // = (0,0,−1) + (−1)·1·2·(1,0,0) + 1·(0,1,0) = (−2, 1, −1), normalised.
    const float s6 = std::sqrt(6.0f);
    EXPECT_NEAR(corner.x, -2.0f / s6, 1e-6f);
    EXPECT_NEAR(corner.y, 1.0f / s6, 1e-6f);
    EXPECT_NEAR(corner.z, -1.0f / s6, 1e-6f);
    Vec2 p;
    ASSERT_TRUE(c.project(Vec3(1, 1, 0), &p));
    EXPECT_GT(p.x, 100);
    EXPECT_LT(p.y, 50);
    // tan(45°) = 1: (1, 1, 0) at distance 5 lands at x = 100 + 100·(1/5)/2, y = 50 − 50/5.
    EXPECT_NEAR(p.x, 110.0f, 1e-3f);
    EXPECT_NEAR(p.y, 40.0f, 1e-3f);
}

/// A regular octahedron: each vertex normal is, by symmetry, its own direction.
void octahedron(std::vector<Vec3>* pos, std::vector<glm::uvec3>* tris) {
    *pos = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    *tris = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
}

TEST(AddMesh, ComputesAreaWeightedSmoothNormalsInWorldSpace) {
    std::vector<Vec3> pos;
    std::vector<glm::uvec3> tris;
    octahedron(&pos, &tris);
    Scene s;
    addMesh(s, "octa", pos, tris, {}, glm::mat4(1.0f), Material{});
    for (size_t i = 0; i < pos.size(); ++i) EXPECT_NEAR(glm::dot(s.normals[i], pos[i]), 1.0f, 1e-6f) << i;

    // Non-uniform scale and a rotation: normals are those of the transformed surface,
    // i.e. the normalised sum of the transformed faces' area vectors.
    const glm::mat4 m = composeTransform(Vec3(2, 0.5f, 1), Vec3(10, 20, 30), Vec3(1, 2, 3));
    Scene t;
    addMesh(t, "octa", pos, tris, {}, m, Material{});
    std::vector<Vec3> expect(pos.size(), Vec3(0));
    for (const auto& tr : tris) {
        const Vec3 a = Vec3(m * glm::vec4(pos[tr.x], 1)), b = Vec3(m * glm::vec4(pos[tr.y], 1)),
                   c = Vec3(m * glm::vec4(pos[tr.z], 1));
        const Vec3 fn = glm::cross(b - a, c - a);
        for (uint32_t v : {tr.x, tr.y, tr.z}) expect[v] += fn;
    }
    for (size_t i = 0; i < pos.size(); ++i) {
        EXPECT_NEAR(glm::dot(t.normals[i], glm::normalize(expect[i])), 1.0f, 1e-5f) << i;
        EXPECT_NEAR(glm::distance(t.positions[i], Vec3(m * glm::vec4(pos[i], 1))), 0.0f, 1e-6f);
    }
}

TEST(AddMesh, TransformsGivenNormalsByInverseTranspose) {
    // A tilted plane's normal, sheared by a non-uniform scale, must stay perpendicular
    // to the transformed triangles (it would not if transformed like a position).
    const Vec3 n = glm::normalize(Vec3(1, 1, 0));
    const Vec3 e1 = glm::normalize(Vec3(1, -1, 0)), e2(0, 0, 1);
    std::vector<Vec3> pos = {Vec3(0), e1, e2};
    std::vector<glm::uvec3> tris = {{0, 1, 2}};
    const glm::mat4 m = composeTransform(Vec3(3, 1, 1), Vec3(0), Vec3(0));
    Scene s;
    addMesh(s, "tri", pos, tris, {n, n, n}, m, Material{});
    const Vec3 w1 = s.positions[1] - s.positions[0], w2 = s.positions[2] - s.positions[0];
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(glm::length(s.normals[i]), 1.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(s.normals[i], w1), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(s.normals[i], w2), 0.0f, 1e-6f);
        EXPECT_GT(glm::dot(s.normals[i], Vec3(1, 1, 0)), 0.0f);
    }
}

TEST(AddMesh, AppendsObjectsWithOffsetsAndMaterials) {
    Scene s;
    Material a, b;
    a.kd = Rgb(0.1f);
    b.kd = Rgb(0.9f);
    addShape(s, "plane", makePlane(2), glm::mat4(1.0f), a);
    addShape(s, "ball", makeSphere(1, 8), glm::translate(glm::mat4(1.0f), Vec3(0, 3, 0)), b);
    ASSERT_EQ(s.objects.size(), 2u);
    EXPECT_EQ(s.objects[1].firstTriangle, 2u);
    EXPECT_EQ(s.objects[1].triangleCount, s.triangles.size() - 2);
    EXPECT_EQ(s.objects[1].materialId, 1u);
    EXPECT_EQ(s.triangleMaterial.front(), 0u);
    EXPECT_EQ(s.triangleMaterial.back(), 1u);
    EXPECT_EQ(s.positions.size(), s.normals.size());
    for (size_t t = 2; t < s.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) EXPECT_GE(s.triangles[t][k], 4u);
    EXPECT_FLOAT_EQ(s.materials[1].kd.r, 0.9f);
    const Bounds bb = s.bounds();
    EXPECT_FLOAT_EQ(bb.hi.y, 4.0f);
    EXPECT_FLOAT_EQ(bb.lo.x, -1.0f);
}

TEST(AddMesh, RejectsBadInput) {
    std::vector<Vec3> pos = {Vec3(0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    Scene s;
    try {
        addMesh(s, "bad", pos, {{0, 1, 3}}, {}, glm::mat4(1.0f), Material{});
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "bad: triangle 0 refers to a vertex beyond the 3 given");
    }
    try {
        addMesh(s, "bad", pos, {{0, 1, 2}}, {Vec3(0, 0, 1)}, glm::mat4(1.0f), Material{});
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "bad: 1 normals for 3 vertices");
    }
    EXPECT_TRUE(s.objects.empty());
}

TEST(Scene, MeanAlbedoIsAreaWeighted) {
    Scene s;
    Material a, b;
    a.kd = Rgb(0.2f);
    b.kd = Rgb(0.5f);
    b.ks = Rgb(0.3f);
    addShape(s, "small", makePlane(1), glm::mat4(1.0f), a);  // area 1
    addShape(s, "big", makePlane(3), glm::mat4(1.0f), b);    // area 9
    EXPECT_NEAR(s.meanAlbedo(), (1 * 0.2f + 9 * 0.8f) / 10, 1e-6f);
    EXPECT_EQ(Scene{}.meanAlbedo(), 0.0f);
}

TEST(Scene, ContentHashTracksWhatChangesTransport) {
    auto make = [] {
        Scene s;
        addShape(s, "p", makePlane(2), glm::mat4(1.0f), Material{});
        addShape(s, "b", makeSphere(0.5f, 12), glm::mat4(1.0f), Material{});
        return s;
    };
    const uint64_t h = make().contentHash();
    Scene same = make();
    same.path = "elsewhere.scene.json";
    same.objects[0].name = "renamed";
    EXPECT_EQ(same.contentHash(), h);

    Scene m = make();
    m.materials[1].exponent = 2;
    EXPECT_NE(m.contentHash(), h);
    Scene c = make();
    c.camera.fovYDeg = 31;
    EXPECT_NE(c.contentHash(), h);
    Scene t = make();
    t.transport.samplesPerPixel = 4;
    EXPECT_NE(t.contentHash(), h);
    Scene g = make();
    g.positions[5].y += 1e-6f;
    EXPECT_NE(g.contentHash(), h);
    Scene r = make();
    r.camera.width = 128;
    EXPECT_NE(r.contentHash(), h);
}

TEST(Primitives, SphereIsWoundOutwardsWithAnalyticNormals) {
    const ShapeMesh m = makeSphere(2.0f, 16);
    EXPECT_EQ(m.positions.size(), 2u + 7u * 16u);
    EXPECT_EQ(m.triangles.size(), 2u * 16u + 2u * 6u * 16u);
    double volume = 0;
    for (const auto& t : m.triangles) {
        const Vec3 a = m.positions[t.x], b = m.positions[t.y], c = m.positions[t.z];
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), a + b + c), 0.0f);
        volume += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    // Inscribed polyhedron: a little under 4/3 π r³.
    EXPECT_LT(volume, 4.0 / 3.0 * kPiD * 8);
    EXPECT_GT(volume, 0.9 * 4.0 / 3.0 * kPiD * 8);
    for (size_t i = 0; i < m.positions.size(); ++i)
        EXPECT_NEAR(glm::distance(m.normals[i] * 2.0f, m.positions[i]), 0.0f, 1e-6f);
}

TEST(Primitives, FitCentresAndScalesTheBoundingBox) {
    const std::vector<Vec3> pts = {{1, 2, 3}, {5, 3, 4}, {2, 10, 3.5f}};
    const glm::mat4 f = fitTransform(pts, 2.0f);
    Vec3 lo(1e9f), hi(-1e9f);
    for (const Vec3& p : pts) {
        const Vec3 q = Vec3(f * glm::vec4(p, 1));
        lo = glm::min(lo, q);
        hi = glm::max(hi, q);
    }
    EXPECT_NEAR(hi.y - lo.y, 2.0f, 1e-6f);
    EXPECT_NEAR((hi.x - lo.x), 2.0f * 4 / 8, 1e-6f);
    EXPECT_NEAR(glm::length(lo + hi), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace envy
