// Integration of a single unoccluded point over the light texels, against closed forms and
// brute-force integration written independently here (Material::eval for the BRDF).
#include "core/transport/texel_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/envmap/cubemap.h"
#include "transport_test_util.h"

namespace envy {
namespace {

using test::phong;

Vec3 unitFromAngles(double theta, double phi) {
    return Vec3(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                float(std::sin(theta) * std::sin(phi)));
}

/// Orthonormal frame with w as the third axis.
void basis(const DVec3& w, DVec3* u, DVec3* v) {
    const DVec3 a = std::abs(w.x) < 0.9 ? DVec3(1, 0, 0) : DVec3(0, 1, 0);
    *u = glm::normalize(glm::cross(a, w));
    *v = glm::cross(w, *u);
}

/// ∫ f(ω) dω over the sphere in polar coordinates about \p axis, finely sampled near the
/// axis (where a Phong lobe about it lives) and coarser beyond.
template <class F>
DVec3 integrateAbout(const DVec3& axis, double dense, F f) {
    DVec3 u, v;
    basis(axis, &u, &v);
    const int steps = 2000, phiSteps = 720;
    DVec3 sum(0);
    const double bands[3] = {0.0, std::min(dense, kPiD), kPiD};
    for (int band = 0; band < 2; ++band) {
        const double lo = bands[band], hi = bands[band + 1];
        if (hi <= lo) continue;
        const double da = (hi - lo) / steps;
        for (int i = 0; i < steps; ++i) {
            const double a = lo + (i + 0.5) * da;
            const double w = std::sin(a) * da * (2 * kPiD / phiSteps);
            for (int k = 0; k < phiSteps; ++k) {
                const double phi = (k + 0.5) * 2 * kPiD / phiSteps;
                const DVec3 d = std::cos(a) * axis + std::sin(a) * (std::cos(phi) * u + std::sin(phi) * v);
                sum += w * f(Vec3(d));
            }
        }
    }
    return sum;
}

Rgb rowSum(const std::vector<Rgb>& row) {
    DVec3 s(0);
    for (const Rgb& v : row) s += DVec3(v);
    return Rgb(s);
}

TEST(TexelTables, SolidAnglesAndFirstMomentsMatchQuadrature) {
    const int n = 4;
    const TexelTables& t = TexelTables::of(n);
    double total = 0;
    DVec3 moment(0);
    for (size_t j = 0; j < t.texelCount(); ++j) {
        total += t.solidAngles[j];
        moment += DVec3(t.firstMoments[j]);
    }
    EXPECT_NEAR(total, 4 * kPiD, 1e-5);
    EXPECT_LT(glm::length(moment), 1e-5);
    // W_j against a 96×96 midpoint quadrature with exact sub-cell solid angles.
    const int k = 96;
    const double step = 2.0 / n, h = step / k;
    for (size_t j = 0; j < t.texelCount(); j += 7) {
        const int face = int(j / (n * n)), tj = int(j % (n * n)) / n, ti = int(j % n);
        DVec3 ref(0);
        for (int v = 0; v < k; ++v)
            for (int u = 0; u < k; ++u) {
                const double a = -1 + ti * step + u * h, b = -1 + tj * step + v * h;
                const double omega = faceRectSolidAngle(a, b, a + h, b + h);
                ref += omega * DVec3(directionOf(Face(face), float(a + h / 2), float(b + h / 2)));
            }
        EXPECT_LT(glm::length(ref - DVec3(t.firstMoments[j])), 2e-4 * glm::length(ref)) << "texel " << j;
        // The centre table is CubeGeometry's, and the corners bound the centre.
        EXPECT_GT(glm::dot(t.centres[j], t.corners[j][0]), t.cosRadius[j] - 1e-6f);
    }
}

TEST(SphericalPolygon, HemisphereClipOfAnOctant) {
    // The octant x, y, z ≥ 0 has ∫ω dω = (π/4)(1, 1, 1); clipped to z ≥ 0 it is unchanged,
    // and its part with x ≥ y is exactly half by symmetry.
    const std::vector<DVec3> octant = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const DVec3 w = sphericalPolygonFirstMoment(octant);
    EXPECT_NEAR(w.x, kPiD / 4, 1e-12);
    EXPECT_NEAR(w.y, kPiD / 4, 1e-12);
    EXPECT_NEAR(w.z, kPiD / 4, 1e-12);
    std::vector<DVec3> out(4);
    const size_t m = clipToHemisphere(octant, glm::normalize(DVec3(1, -1, 0)), out);
    ASSERT_EQ(m, 3u);  // (1,0,0), the crossing (½,½,0), and (0,0,1) on the plane
    const DVec3 half = sphericalPolygonFirstMoment(std::span<const DVec3>(out.data(), m));
    // Half the octant's cosine-weighted area about +z: π/8.
    EXPECT_NEAR(half.z, kPiD / 8, 1e-12);
}

// The white-furnace identity at a point: Σ_j ∫_texel max(0, ω·n)/π dω = 1 for any normal,
// which needs the texels cut by the horizon integrated exactly.
TEST(TexelIntegrator, UnoccludedDiffusePointSumsToAlbedo) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    const Rgb kd(0.2f, 0.5f, 0.8f);
    for (int n : {1, 2, 4, 8, 16}) {
        TexelIntegrator integ(n);
        for (int trial = 0; trial < 12; ++trial) {
            const Vec3 normal = unitFromAngles(std::acos(1 - 2 * u(rng)), 2 * kPiD * u(rng));
            const Vec3 view = glm::normalize(normal + Vec3(0.3f, -0.2f, 0.1f));
            ShadingPoint p{Vec3(0), normal, normal, view, test::diffuse(kd)};
            std::vector<Rgb> row(integ.tables().texelCount(), Rgb(0));
            integ.accumulateUnoccluded(p, 1.0f, row);
            const Rgb s = rowSum(row);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(s[c], kd[c], 2e-5 * kd[c]) << "N=" << n << " trial " << trial;
        }
    }
}

// Shading normal tilted off the geometric one (smooth normals on a coarse mesh): the domain
// is clipped by both horizons; compared with brute force over the sphere.
TEST(TexelIntegrator, DiffuseClippedByBothHorizonsMatchesBruteForce) {
    const Vec3 ng = glm::normalize(Vec3(0.3f, 1.0f, -0.2f));
    for (double tilt : {0.1, 0.3, 0.6}) {
        DVec3 u, v;
        basis(DVec3(ng), &u, &v);
        const Vec3 ns = Vec3(std::cos(tilt) * DVec3(ng) + std::sin(tilt) * u);
        const DVec3 ref = integrateAbout(DVec3(ng), kPiD, [&](const Vec3& w) {
            return glm::dot(ng, w) > 0 ? DVec3(std::max(0.0f, glm::dot(ns, w)) / kPiD) : DVec3(0);
        });
        for (int n : {2, 8}) {
            TexelIntegrator integ(n);
            std::vector<TexelTerm> terms;
            integ.integrate(ShadingPoint{Vec3(0), ns, ng, ng, test::diffuse(Rgb(1))}, terms);
            double sum = 0;
            for (const TexelTerm& t : terms) {
                sum += t.diffuse;
                EXPECT_GT(glm::dot(t.direction, ng), 0.0f) << "visibility ray below the geometric horizon";
            }
            EXPECT_NEAR(sum, ref.x, 2e-4) << "tilt " << tilt << " N=" << n;
            EXPECT_LT(sum, 1.0);
        }
    }
}

struct PhongCase {
    float exponent;
    double viewDeg;
};

class PhongAlbedo : public ::testing::TestWithParam<PhongCase> {};

// Σ_j T_j equals the hemispherical albedo ∫ ρ cos dω computed by brute force with the
// scene's own BRDF, for a lobe wider than a texel (e = 1) and far sharper (e = 500).
TEST_P(PhongAlbedo, RowSumMatchesBruteForce) {
    const PhongCase pc = GetParam();
    const Vec3 n = glm::normalize(Vec3(0.2f, 1.0f, 0.35f));
    DVec3 u, v;
    basis(DVec3(n), &u, &v);
    const double a = pc.viewDeg * kPiD / 180;
    const Vec3 wo = Vec3(std::cos(a) * DVec3(n) + std::sin(a) * u);
    const Material m = phong(Rgb(0.0f), Rgb(0.9f, 0.6f, 0.3f), pc.exponent);
    const Vec3 r = 2.0f * glm::dot(n, wo) * n - wo;
    const DVec3 ref = integrateAbout(DVec3(r), 12.0 / std::sqrt(double(pc.exponent)), [&](const Vec3& w) {
        const float c = glm::dot(n, w);
        return c > 0 ? DVec3(m.eval(w, wo, n) * c) : DVec3(0);
    });
    for (int faceRes : {4, 8, 32}) {
        TexelIntegrator integ(faceRes);
        std::vector<Rgb> row(integ.tables().texelCount(), Rgb(0));
        integ.accumulateUnoccluded(ShadingPoint{Vec3(0), n, n, wo, m}, 1.0f, row);
        const Rgb s = rowSum(row);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(s[c], ref[c], 3e-3 * ref[c] + 1e-6) << "e=" << pc.exponent << " N=" << faceRes;
    }
}

INSTANTIATE_TEST_SUITE_P(Exponents, PhongAlbedo,
                         ::testing::Values(PhongCase{1, 0}, PhongCase{1, 60}, PhongCase{50, 0},
                                           PhongCase{50, 40}, PhongCase{500, 0}, PhongCase{500, 35},
                                           PhongCase{500, 75}));

// Each texel of a sharp lobe (e = 500, the paper's highest) matches its own brute-force
// integral, not only the sum: no texel is over- or under-sampled.
TEST(TexelIntegrator, SharpLobeTexelsMatchBruteForce) {
    const Vec3 n = glm::normalize(Vec3(-0.3f, 1.0f, 0.1f));
    const Vec3 wo = glm::normalize(Vec3(0.6f, 0.7f, 0.2f));
    const Material m = phong(Rgb(0.1f), Rgb(0.8f), 500);
    for (int faceRes : {4, 8}) {
        TexelIntegrator integ(faceRes);
        std::vector<Rgb> row(integ.tables().texelCount(), Rgb(0));
        integ.accumulateUnoccluded(ShadingPoint{Vec3(0), n, n, wo, m}, 1.0f, row);
        const int k = 640 / faceRes;
        const double step = 2.0 / faceRes, h = step / k;
        double maxRef = 0, absErr = 0, total = 0, worst = 0;
        std::vector<double> ref(row.size());
        for (size_t j = 0; j < row.size(); ++j) {
            const int face = int(j / size_t(faceRes * faceRes));
            const int tj = int(j % size_t(faceRes * faceRes)) / faceRes, ti = int(j % size_t(faceRes));
            double s = 0;
            for (int b = 0; b < k; ++b)
                for (int a = 0; a < k; ++a) {
                    const double a0 = -1 + ti * step + a * h, b0 = -1 + tj * step + b * h;
                    const Vec3 w = directionOf(Face(face), float(a0 + h / 2), float(b0 + h / 2));
                    const float c = glm::dot(n, w);
                    if (c > 0) s += faceRectSolidAngle(a0, b0, a0 + h, b0 + h) * m.eval(w, wo, n).g * c;
                }
            ref[j] = s;
            maxRef = std::max(maxRef, s);
        }
        for (size_t j = 0; j < row.size(); ++j) {
            absErr += std::abs(row[j].g - ref[j]);
            total += ref[j];
            if (ref[j] > 0.01 * maxRef) worst = std::max(worst, std::abs(row[j].g - ref[j]) / ref[j]);
        }
        EXPECT_LT(worst, 0.01) << "N=" << faceRes;
        EXPECT_LT(absErr / total, 0.003) << "N=" << faceRes;
    }
}

// Turning the whole configuration (normal and viewer) leaves the albedo unchanged, so the
// row sum must stay flat while the e = 500 lobe (σ ≈ 0.045 rad) slides across texels of
// ≈ 0.22 rad (N = 8); texel aliasing would show as steps or ripples. The same sum taken
// at texel centres (one sample per texel) swings by tens of percent, as a check that the
// sweep does cross texel boundaries.
TEST(TexelIntegrator, SharpLobeRowSumIsSmoothUnderTinyRotations) {
    const int faceRes = 8;
    TexelIntegrator integ(faceRes);
    const TexelTables& tables = integ.tables();
    const Material m = phong(Rgb(0.0f), Rgb(1.0f), 500);
    const Vec3 n0 = glm::normalize(Vec3(0.1f, 1.0f, 0.2f));
    const Vec3 wo0 = glm::normalize(Vec3(0.5f, 0.8f, -0.1f));
    const Vec3 axis = glm::normalize(Vec3(0.2f, 0.3f, 1.0f));
    std::vector<double> sums, naive;
    for (int i = 0; i <= 150; ++i) {
        const Mat3 rot = Mat3(glm::rotate(glm::mat4(1.0f), 0.002f * float(i), axis));
        std::vector<Rgb> row(tables.texelCount(), Rgb(0));
        const Vec3 n = glm::normalize(rot * n0), wo = glm::normalize(rot * wo0);
        integ.accumulateUnoccluded(ShadingPoint{Vec3(0), n, n, wo, m}, 1.0f, row);
        sums.push_back(rowSum(row).r);
        double s = 0;
        for (size_t j = 0; j < tables.texelCount(); ++j) {
            const Vec3& c = tables.centres[j];
            if (glm::dot(c, n) > 0) s += tables.solidAngles[j] * m.eval(c, wo, n).r * glm::dot(c, n);
        }
        naive.push_back(s);
    }
    auto spread = [](const std::vector<double>& v, double* maxStep) {
        double lo = v[0], hi = v[0];
        *maxStep = 0;
        for (size_t i = 1; i < v.size(); ++i) {
            lo = std::min(lo, v[i]);
            hi = std::max(hi, v[i]);
            *maxStep = std::max(*maxStep, std::abs(v[i] - v[i - 1]) / v[0]);
        }
        return (hi - lo) / v[0];
    };
    double maxStep = 0, naiveStep = 0;
    EXPECT_LT(spread(sums, &maxStep), 1e-3);
    EXPECT_LT(maxStep, 5e-4);
    EXPECT_GT(spread(naive, &naiveStep), 0.1);
}

TEST(TexelIntegrator, TermsAreSortedAndSkipTexelsBelowTheHorizon) {
    TexelIntegrator integ(8);
    const Vec3 n = glm::normalize(Vec3(1, 2, 3));
    std::vector<TexelTerm> terms;
    integ.integrate(ShadingPoint{Vec3(0), n, n, n, test::diffuse(Rgb(0.5f))}, terms);
    ASSERT_FALSE(terms.empty());
    for (size_t i = 1; i < terms.size(); ++i) EXPECT_LT(terms[i - 1].texel, terms[i].texel);
    // About half the 384 texels are above the horizon; none entirely below is listed.
    EXPECT_GT(terms.size(), 170u);
    EXPECT_LT(terms.size(), 230u);
    const TexelTables& t = integ.tables();
    for (const TexelTerm& term : terms) {
        bool anyAbove = false;
        for (const Vec3& c : t.corners[term.texel]) anyAbove |= glm::dot(c, n) > -1e-6f;
        EXPECT_TRUE(anyAbove);
    }
}

}  // namespace
}  // namespace envy
