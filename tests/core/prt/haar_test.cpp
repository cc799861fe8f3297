// Tests of core/prt/haar.cpp: exact round trip, orthonormality (checked on the explicit
// matrix), closed-form coefficients, support sizes, errors.
#include "core/prt/haar.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/util/error.h"

namespace envy {
namespace {

std::vector<float> randomFace(int n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<float> f(size_t(n) * n);
    for (float& v : f) v = u(rng);
    return f;
}

TEST(Haar, RoundTripIsExactToFloatPrecisionForAllSizes) {
    for (int n = 1; n <= 64; n *= 2) {
        for (uint32_t seed = 1; seed <= 3; ++seed) {
            const std::vector<float> orig = randomFace(n, seed * 97 + uint32_t(n));
            std::vector<float> f = orig;
            haar::forward(f, n);
            haar::inverse(f, n);
            // Each level is a 4-term sum/2: rounding grows ~log2(N) ulps at most.
            for (size_t k = 0; k < f.size(); ++k)
                ASSERT_NEAR(f[k], orig[k], 1e-6f) << "N=" << n << " k=" << k;
        }
    }
}

TEST(Haar, RgbAndCubeTransformsMatchPerChannelPerFace) {
    const int n = 8;
    std::vector<Rgb> cube(6 * n * n);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-2, 2);
    for (Rgb& c : cube) c = Rgb(u(rng), u(rng), u(rng));
    std::vector<Rgb> w = cube;
    haar::forwardCube(w, n);
    for (int f = 0; f < 6; ++f)
        for (int c = 0; c < 3; ++c) {
            std::vector<float> face(size_t(n) * n);
            for (int k = 0; k < n * n; ++k) face[size_t(k)] = cube[size_t(f * n * n + k)][c];
            haar::forward(face, n);
            for (int k = 0; k < n * n; ++k) ASSERT_FLOAT_EQ(w[size_t(f * n * n + k)][c], face[size_t(k)]);
        }
    haar::inverseCube(w, n);
    for (size_t k = 0; k < w.size(); ++k)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(w[k][c], cube[k][c], 1e-5f);
}

TEST(Haar, TransformMatrixIsOrthogonal) {
    // Build W column by column from basis vectors and check WᵀW = I exactly (entries are
    // ±2^-k, so float arithmetic is exact here).
    for (int n : {2, 4, 8}) {
        const int m = n * n;
        auto cols = std::vector<std::vector<float>>(size_t(m));
        for (int k = 0; k < m; ++k) {
            cols[size_t(k)].assign(size_t(m), 0);
            cols[size_t(k)][size_t(k)] = 1;
            haar::forward(cols[size_t(k)], n);
        }
        for (int a = 0; a < m; ++a)
            for (int b = 0; b < m; ++b) {
                double d = 0;
                for (int r = 0; r < m; ++r)
                    d += double(cols[size_t(a)][size_t(r)]) * cols[size_t(b)][size_t(r)];
                ASSERT_NEAR(d, a == b ? 1.0 : 0.0, 1e-7) << "N=" << n << " columns " << a << "," << b;
            }
    }
}

TEST(Haar, DotProductIsPreserved) {
    for (int n = 1; n <= 64; n *= 2) {
        std::vector<float> x = randomFace(n, 11), y = randomFace(n, 12);
        double before = 0, after = 0;
        for (size_t k = 0; k < x.size(); ++k) before += double(x[k]) * y[k];
        haar::forward(x, n);
        haar::forward(y, n);
        for (size_t k = 0; k < x.size(); ++k) after += double(x[k]) * y[k];
        EXPECT_NEAR(after, before, 1e-5 * (1 + std::abs(before))) << "N=" << n;
    }
}

TEST(Haar, ClosedFormCoefficients) {
    // 2×2: rows (a b / c d) = (1 2 / 3 4).
    std::vector<float> f = {1, 2, 3, 4};
    haar::forward(f, 2);
    EXPECT_FLOAT_EQ(f[0], 5.0f);   // (1+2+3+4)/2
    EXPECT_FLOAT_EQ(f[1], -1.0f);  // H (a−b+c−d)/2
    EXPECT_FLOAT_EQ(f[2], -2.0f);  // V (a+b−c−d)/2
    EXPECT_FLOAT_EQ(f[3], 0.0f);   // D (a−b−c+d)/2
    // A constant face has only its scaling coefficient, = value·N.
    std::vector<float> c(64, 3.0f);
    haar::forward(c, 8);
    EXPECT_FLOAT_EQ(c[0], 24.0f);
    for (size_t k = 1; k < c.size(); ++k) EXPECT_EQ(c[k], 0.0f);
    // A single texel at (i, j) = (5, 2) of an 8² face: one scaling term 1/8 and 3 details per level.
    std::vector<float> d(64, 0.0f);
    d[2 * 8 + 5] = 1;
    haar::forward(d, 8);
    int nonZero = 0;
    for (float v : d) nonZero += v != 0;
    EXPECT_EQ(nonZero, 1 + 3 * 3);
    EXPECT_FLOAT_EQ(d[0], 0.125f);
    // Finest level: the texel is "b" of block (x, y) = (2, 1), so H = −½ at (6, 1), V = ½ at
    // (2, 5), D = −½ at (6, 5).
    EXPECT_FLOAT_EQ(d[1 * 8 + 6], -0.5f);
    EXPECT_FLOAT_EQ(d[5 * 8 + 2], 0.5f);
    EXPECT_FLOAT_EQ(d[5 * 8 + 6], -0.5f);
}

TEST(Haar, SupportSides) {
    EXPECT_EQ(haar::supportSide(0, 0, 64), 64);
    EXPECT_EQ(haar::supportSide(1, 0, 64), 64);
    EXPECT_EQ(haar::supportSide(1, 1, 64), 64);
    EXPECT_EQ(haar::supportSide(2, 3, 64), 32);
    EXPECT_EQ(haar::supportSide(63, 40, 64), 2);
    EXPECT_EQ(haar::supportSide(32, 0, 64), 2);
    EXPECT_EQ(haar::supportSide(31, 31, 64), 4);
    // The support agrees with where a detail's basis function is non-zero.
    const int n = 16;
    for (int k = 1; k < n * n; ++k) {
        std::vector<float> e(size_t(n) * n, 0.0f);
        e[size_t(k)] = 1;
        haar::inverse(e, n);
        int nz = 0;
        for (float v : e) nz += v != 0;
        const int side = haar::supportSide(k % n, k / n, n);
        ASSERT_EQ(nz, side * side) << "coefficient " << k;
    }
    EXPECT_TRUE(haar::isScaling(0, 4));
    EXPECT_TRUE(haar::isScaling(32, 4));
    EXPECT_FALSE(haar::isScaling(33, 4));
}

TEST(Haar, RejectsBadSizes) {
    std::vector<float> f(9);
    try {
        haar::forward(f, 3);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "haar: face resolution 3 is not a power of two");
    }
    std::vector<float> g(10);
    EXPECT_THROW(haar::forward(g, 4), Error);
    std::vector<float> c(16);
    try {
        haar::forwardCube(c, 4);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "haar: expected 96 values for 6 face(s) of 4², got 16");
    }
}

}  // namespace
}  // namespace envy
