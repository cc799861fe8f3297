// §3.2 sharpen: shrink toward the centre by s, energy kept per component.
#include <gtest/gtest.h>

#include "core/edit/cube_topology.h"
#include "core/edit/warp.h"
#include "core/util/error.h"

namespace envy {
namespace {

CubeMap disc(int n, const Vec3& c, float radius, const Rgb& v, CubeMap m = {}) {
    if (m.empty()) m = CubeMap(n);
    for (size_t k = 0; k < m.texelCount(); ++k)
        if (angleBetween(m.direction(k), glm::normalize(c)) < radius) {
            // A soft profile so the brightest texel is the centre.
            const float t = angleBetween(m.direction(k), glm::normalize(c)) / radius;
            m[k] += v * (1.5f - t);
        }
    return m;
}

/// √E[θ²] of the energy about c, restricted to directions within \p within of c.
double rmsAngle(const CubeMap& m, const Vec3& c, float within = 4) {
    double num = 0, den = 0;
    for (size_t k = 0; k < m.texelCount(); ++k) {
        const float a = angleBetween(m.direction(k), c);
        if (a > within) continue;
        const double e = double(luminance(m[k])) * m.solidAngle(k);
        num += e * a * a;
        den += e;
    }
    return std::sqrt(num / den);
}

Rgb energyNear(const CubeMap& m, const Vec3& c, float within) {
    glm::dvec3 e(0);
    for (size_t k = 0; k < m.texelCount(); ++k)
        if (angleBetween(m.direction(k), c) < within) e += glm::dvec3(m[k]) * double(m.solidAngle(k));
    return Rgb(e);
}

TEST(Sharpen, RatioOneIsTheIdentity) {
    const int n = 32;
    const Vec3 c = glm::normalize(Vec3(1, 0.9f, 0.2f));  // across a face edge
    const CubeMap m = disc(n, c, 0.4f, Rgb(10, 5, 2));
    const CubeMap s = sharpenMap(m, 1.0);
    for (size_t k = 0; k < m.texelCount(); ++k)
        for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(s[k][ch], m[k][ch], 1e-4f * 15);
}

TEST(Sharpen, ShrinksByTheRatioAndKeepsEnergy) {
    const int n = 64;
    const Vec3 c = glm::normalize(Vec3(0.2f, 1, -0.3f));
    const CubeMap m = disc(n, c, 0.5f, Rgb(4, 3, 2));
    const Vec3 centre = m.direction(m.texelIndexOf(c));
    for (double s : {0.75, 0.5, 0.25}) {
        const CubeMap out = sharpenMap(m, s);
        const Rgb e0 = m.integral(), e1 = out.integral();
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(e1[ch], e0[ch], 1e-5f * e0[ch]);
        // Everything lies within s·r (plus a texel) of the centre, and the spread shrinks by s.
        for (size_t k = 0; k < out.texelCount(); ++k)
            if (luminance(out[k]) > 0)
                EXPECT_LT(angleBetween(out.direction(k), centre), float(s) * 0.5f + 0.05f);
        EXPECT_NEAR(rmsAngle(out, centre) / rmsAngle(m, centre), s, 0.08 * s) << "s = " << s;
    }
}

TEST(Sharpen, ComponentsShrinkIndependently) {
    const int n = 32;
    const Vec3 a = glm::normalize(Vec3(1, 0.2f, 0.1f)), b = glm::normalize(Vec3(-0.3f, -1, 0.6f));
    CubeMap m = disc(n, a, 0.35f, Rgb(8));
    m = disc(n, b, 0.25f, Rgb(1, 2, 3), m);
    const CubeMap out = sharpenMap(m, 0.5);
    for (const auto& [c, r] : {std::pair{a, 0.35f}, std::pair{b, 0.25f}}) {
        const Vec3 centre = m.direction(m.texelIndexOf(c));
        const Rgb before = energyNear(m, c, r + 0.1f), after = energyNear(out, c, r + 0.1f);
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(after[ch], before[ch], 1e-4f * before[ch]);
        EXPECT_LT(rmsAngle(out, centre, r + 0.1f), 0.6 * rmsAngle(m, centre, r + 0.1f));
    }
}

TEST(Sharpen, GivenCentreAndErrors) {
    const int n = 32;
    const Vec3 c = glm::normalize(Vec3(0, 0, 1));
    const CubeMap m = disc(n, c, 0.4f, Rgb(1));
    const Vec3 off = glm::normalize(Vec3(0.2f, 0, 1));  // shrink toward a point off-centre
    const CubeMap out = sharpenMap(m, 0.5, off);
    Vec3 centroid(0);
    for (size_t k = 0; k < out.texelCount(); ++k) centroid += out.direction(k) * out[k].r * out.solidAngle(k);
    // The centroid moves halfway toward `off`.
    EXPECT_NEAR(angleBetween(glm::normalize(centroid), off), 0.5f * angleBetween(c, off), 0.03f);
    EXPECT_THROW(sharpenMap(m, 0), Error);
    EXPECT_THROW(sharpenMap(m, 0.5, Vec3(0)), Error);
}

}  // namespace
}  // namespace envy
