// §3.2 blur against the closed-form kernel moments and brute-force evaluations.
#include "core/edit/blur.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include "core/edit/layers.h"
#include "core/util/error.h"

namespace envy {
namespace {

/// The paper's formula summed over all texel pairs, in double, then energy-normalised.
CubeMap bruteForceBlur(const CubeMap& src, double k) {
    const CubeGeometry& g = src.geometry();
    CubeMap out(src.faceRes());
    tbb::parallel_for(size_t(0), src.texelCount(), [&](size_t i) {
        const glm::dvec3 di(g.directions[i]);
        glm::dvec3 num(0);
        double den = 0;
        for (size_t j = 0; j < src.texelCount(); ++j) {
            const double w = std::exp(k * (glm::dot(di, glm::dvec3(g.directions[j])) - 1)) * g.solidAngles[j];
            num += w * glm::dvec3(src[j]);
            den += w;
        }
        out[i] = Rgb(num / den);
    });
    const Rgb a = src.integral(), b = out.integral();
    out *= Rgb(a.r / b.r, a.g / b.g, a.b / b.b);
    return out;
}

/// The exact discrete sum at larger sizes: the full-resolution gather (truncated at 10⁻⁴,
/// which the brute-force test bounds), energy-normalised like blurMap.
CubeMap exactBlur(const CubeMap& src, double k) {
    CubeMap out = gaussianGather(src, src.faceRes(), k);
    const Rgb a = src.integral(), b = out.integral();
    out *= Rgb(a.r / b.r, a.g / b.g, a.b / b.b);
    return out;
}

/// Σ|a − ref|Ω / Σ|ref|Ω (colour distances).
double relativeL1(const CubeMap& a, const CubeMap& ref) {
    double err = 0, total = 0;
    for (size_t q = 0; q < ref.texelCount(); ++q) {
        err += glm::length(glm::dvec3(a[q] - ref[q])) * ref.solidAngle(q);
        total += glm::length(glm::dvec3(ref[q])) * ref.solidAngle(q);
    }
    return err / total;
}

/// max|a − ref| / max|ref|.
double maxOfPeak(const CubeMap& a, const CubeMap& ref) {
    double err = 0, peak = 0;
    for (size_t q = 0; q < ref.texelCount(); ++q) {
        err = std::max(err, double(glm::length(a[q] - ref[q])));
        peak = std::max(peak, double(glm::length(ref[q])));
    }
    return err / peak;
}

/// E[1 − cos θ] of a map's energy about \p c.
double spread(const CubeMap& m, const Vec3& c) {
    double num = 0, den = 0;
    for (size_t k = 0; k < m.texelCount(); ++k) {
        const double e = double(m[k].g) * m.solidAngle(k);
        num += e * (1.0 - glm::dot(glm::dvec3(m.direction(k)), glm::dvec3(c)));
        den += e;
    }
    return num / den;
}

/// A sky-like map: a gradient, a bright 0.2 rad disc (a sun 1000× the sky), a dimmer
/// coloured 0.5 rad disc and one-texel speckles.
CubeMap testSky(int n) {
    CubeMap m(n);
    for (size_t q = 0; q < m.texelCount(); ++q) {
        const Vec3 d = m.direction(q);
        m[q] = Rgb(0.2f + std::max(0.0f, d.y), 0.1f, 0.05f);
        if (glm::dot(d, glm::normalize(Vec3(1, 1, 0.2f))) > std::cos(0.2f)) m[q] = Rgb(200, 160, 120);
        if (glm::dot(d, glm::normalize(Vec3(-1, 0.1f, -0.4f))) > std::cos(0.5f)) m[q] += Rgb(2, 3, 4);
        if ((q * 2654435761u >> 7) % 29 == 0) m[q] += Rgb(5, 1, 1);
    }
    return m;
}

TEST(Blur, MeanCosineClosedFormAndInverse) {
    for (double k : {1e-4, 0.01, 0.5, 3.0, 25.0, 400.0, 1e5}) {
        const double expected = k < 1e-3 ? k / 3 : 1 / std::tanh(k) - 1 / k;
        EXPECT_NEAR(meanCosine(k), expected, 1e-9);
        EXPECT_NEAR(sharpnessForMeanCosine(meanCosine(k)), k, 1e-6 * k);
    }
}

TEST(Blur, PointLightSpreadsToTheKernelWidth) {
    // A point light blurred with e^{k(ω·ω'−1)} has E[cos θ] = A(k) = coth k − 1/k about it,
    // so E[1 − cos θ] = 1 − A(k). At 32² per face k < 380 gathers boxes, larger k the texels
    // (k = 300: σ is 0.9 texel; narrower kernels cannot spread a one-texel light less).
    const int n = 32;
    CubeMap m(n);
    const size_t at = m.texelIndexOf(Vec3(0.05f, 0.03f, 1));
    m[at] = Rgb(1, 500, 1);
    const Vec3 c = m.direction(at);
    for (double k : {0.5, 3.0, 12.0, 30.0, 100.0, 300.0}) {
        const CubeMap b = blurMap(m, k);
        EXPECT_NEAR(b.integral().g, m.integral().g, 1e-5 * m.integral().g) << k;
        const double expected = 1.0 - meanCosine(k);
        EXPECT_NEAR(spread(b, c), expected, 0.02 * expected) << "k = " << k;
        for (size_t q = 0; q < b.texelCount(); ++q) ASSERT_GE(b[q].g, 0.0f);
    }
}

TEST(Blur, MatchesTheBruteForceSum) {
    // 32² per face: k ≤ 150 gathers boxes of 4×4 to 8×8 texels (refined around the discs
    // and speckles), k ≥ 600 the texels themselves, exact but for the 10⁻⁴ truncation.
    const CubeMap m = testSky(32);
    for (double k : {1.0, 3.0, 30.0, 150.0, 600.0, 3000.0}) {
        const CubeMap fast = blurMap(m, k), ref = bruteForceBlur(m, k);
        const double l1 = relativeL1(fast, ref), peak = maxOfPeak(fast, ref);
        EXPECT_LT(l1, k >= 600 ? 1e-4 : 3e-3) << "k = " << k;
        EXPECT_LT(peak, k >= 600 ? 1e-4 : 5e-3) << "k = " << k;
    }
}

TEST(Blur, BoxesMatchTheExactSumAtFullSize) {
    // 64² per face against the exact full-resolution gather: boxes of 2×2 to 8×8 texels;
    // k = 1 is evaluated at 32² and interpolated.
    const CubeMap m = testSky(64);
    for (double k : {1.0, 10.0, 100.0, 400.0}) {
        const CubeMap fast = blurMap(m, k), ref = exactBlur(m, k);
        const double l1 = relativeL1(fast, ref), peak = maxOfPeak(fast, ref);
        EXPECT_LT(l1, 3e-3) << "k = " << k;
        EXPECT_LT(peak, 5e-3) << "k = " << k;
    }
}

TEST(Blur, OddResolutionsAreExact) {
    // Tiles of 2×2 (6 per face) and of one texel (5): the texel gather, no boxes. One-texel
    // tiles truncate each pair exactly at 10⁻⁴ (larger tiles keep more), which against
    // the 1000× contrast of the disc is a few 10⁻⁴ of the sky.
    for (int n : {6, 5}) {
        const CubeMap m = testSky(n);
        for (double k : {2.0, 40.0}) {
            const double l1 = relativeL1(blurMap(m, k), bruteForceBlur(m, k));
            EXPECT_LT(l1, 1e-3) << "n = " << n << ", k = " << k;
        }
    }
}

TEST(Blur, ConstantStaysConstantAndErrorsAreChecked) {
    // 8² per face gathers texels at every k; 64² gathers boxes for k = 1, 30, 1000.
    for (int n : {8, 64}) {
        const CubeMap c(n, Rgb(2, 3, 4));
        for (double k : {0.1, 1.0, 30.0, 1000.0, 1e4}) {
            const CubeMap b = blurMap(c, k);
            for (size_t q = 0; q < b.texelCount(); ++q)
                for (int ch = 0; ch < 3; ++ch)
                    ASSERT_NEAR(b[q][ch], c[q][ch], 1e-5f * c[q][ch]) << n << " " << k;
        }
    }
    EXPECT_THROW(blurMap(CubeMap(8), 0), Error);
    EXPECT_THROW(blurMap(CubeMap(8), -3), Error);
    EXPECT_THROW(blurMap(CubeMap(8), std::nan("")), Error);
    // A kernel far narrower than a texel leaves the map as it is.
    CubeMap p(8);
    p[100] = Rgb(7);
    const CubeMap b = blurMap(p, 1e7);
    EXPECT_NEAR(b[100].r, 7.0f, 1e-5f);
}

TEST(Blur, DarkStaysDarkAndCancels) {
    // Light on one face only: the gather skips dark regions, and the far face stays black.
    CubeMap m(32);
    for (int j = 10; j < 20; ++j)
        for (int i = 10; i < 20; ++i) m.at(Face::PosZ, i, j) = Rgb(1, 2, 3);
    const CubeMap b = blurMap(m, 200);
    for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i) ASSERT_EQ(b.at(Face::NegZ, i, j), Rgb(0));
    EXPECT_NEAR(b.integral().b, m.integral().b, 1e-5 * m.integral().b);
    int calls = 0;
    EXPECT_THROW(blurMap(m, 200, [&](double) { return ++calls < 2; }), Cancelled);
    EXPECT_THROW(blurMap(m, 5000, [&](double) { return false; }), Cancelled);
}

}  // namespace
}  // namespace envy
