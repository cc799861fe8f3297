// §3.2 blur against the closed-form kernel moments and a brute-force O(N²) evaluation.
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

TEST(Blur, MeanCosineClosedFormAndInverse) {
    for (double k : {1e-4, 0.01, 0.5, 3.0, 25.0, 400.0, 1e5}) {
        const double expected = k < 1e-3 ? k / 3 : 1 / std::tanh(k) - 1 / k;
        EXPECT_NEAR(meanCosine(k), expected, 1e-9);
        EXPECT_NEAR(sharpnessForMeanCosine(meanCosine(k)), k, 1e-6 * k);
    }
}

TEST(Blur, PointLightSpreadsToTheKernelWidth) {
    // A point light blurred with e^{k(ω·ω'−1)} has E[cos θ] = A(k) = coth k − 1/k about it,
    // so E[1 − cos θ] = 1 − A(k); small k use the coarse levels, large k the direct gather.
    const int n = 32;
    CubeMap m(n);
    const size_t at = m.texelIndexOf(Vec3(0.05f, 0.03f, 1));
    m[at] = Rgb(1, 500, 1);
    const Vec3 c = m.direction(at);
    for (double k : {0.5, 3.0, 12.0, 30.0, 100.0}) {
        const CubeMap b = blurMap(m, k);
        EXPECT_NEAR(b.integral().g, m.integral().g, 1e-5 * m.integral().g) << k;
        const double expected = 1.0 - meanCosine(k);
        EXPECT_NEAR(spread(b, c), expected, 0.02 * expected) << "k = " << k;
        for (size_t q = 0; q < b.texelCount(); ++q) ASSERT_GE(b[q].g, 0.0f);
    }
}

TEST(Blur, MatchesTheBruteForceSum) {
    // 32² per face: k = 3 and 30 take the coarse route (16² destinations), 150 and 600 the
    // direct gather at 32².
    const int n = 32;
    CubeMap m(n);
    for (size_t q = 0; q < m.texelCount(); ++q) {
        const Vec3 d = m.direction(q);
        m[q] = Rgb(0.2f + std::max(0.0f, d.y), 0.1f, 0.0f);
        if (glm::dot(d, glm::normalize(Vec3(1, 1, 0.2f))) > std::cos(0.2f)) m[q] = Rgb(50, 40, 30);
        if (glm::dot(d, glm::normalize(Vec3(-1, 0.1f, -0.4f))) > std::cos(0.5f)) m[q] += Rgb(2, 3, 4);
    }
    for (double k : {3.0, 30.0, 150.0, 600.0}) {
        const CubeMap fast = blurMap(m, k), ref = bruteForceBlur(m, k);
        double err = 0, total = 0;
        for (size_t q = 0; q < m.texelCount(); ++q) {
            err += glm::length(glm::dvec3(fast[q] - ref[q])) * m.solidAngle(q);
            total += glm::length(glm::dvec3(ref[q])) * m.solidAngle(q);
        }
        EXPECT_LT(err / total, k >= 150 ? 1e-3 : 0.01) << "k = " << k;  // direct gather: truncation only
    }
}

TEST(Blur, ConstantStaysConstantAndErrorsAreChecked) {
    const CubeMap c(8, Rgb(2, 3, 4));
    for (double k : {0.1, 5.0, 1e4}) {
        const CubeMap b = blurMap(c, k);
        for (size_t q = 0; q < b.texelCount(); ++q)
            for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(b[q][ch], c[q][ch], 1e-4f * c[q][ch]);
    }
    EXPECT_THROW(blurMap(c, 0), Error);
    EXPECT_THROW(blurMap(c, -3), Error);
    // A kernel far narrower than a texel leaves the map as it is.
    CubeMap p(8);
    p[100] = Rgb(7);
    const CubeMap b = blurMap(p, 1e7);
    EXPECT_NEAR(b[100].r, 7.0f, 1e-5f);
}

}  // namespace
}  // namespace envy
