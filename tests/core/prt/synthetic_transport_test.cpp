// Tests of core/prt/synthetic_transport.cpp: blocks equal rows, the closed-form energy of
// an unshadowed diffuse floor, the sphere's shadow, and that its structure needs the
// wavelet terms the paper's settings assume.
#include "core/prt/synthetic_transport.h"

#include <gtest/gtest.h>

#include "core/envmap/cubemap.h"
#include "core/prt/compressed_transport.h"

namespace envy {
namespace {

TEST(SyntheticTransport, BlocksEqualRows) {
    const SyntheticTransport t(9, 8, 4);
    std::vector<Rgb> row(t.texelCount());
    size_t seen = 0;
    t.forEachBlock([&](uint32_t first, uint32_t count, std::span<const Rgb> rows) {
        ASSERT_EQ(rows.size(), size_t(count) * t.texelCount());
        for (uint32_t q = 0; q < count; ++q) {
            t.readRow(first + q, row);
            for (size_t j = 0; j < row.size(); ++j) ASSERT_EQ(rows[q * t.texelCount() + j], row[j]);
        }
        seen += count;
    });
    EXPECT_EQ(seen, 72u);
    EXPECT_NE(SyntheticTransport(9, 8, 4).key(), SyntheticTransport(9, 8, 8).key());
    EXPECT_EQ(SyntheticTransport(9, 8, 4).key(), t.key());
    EXPECT_THROW(SyntheticTransport(0, 8, 4), Error);
}

TEST(SyntheticTransport, FloorIntegratesToItsAlbedoLessTheSphereShadow) {
    // A white furnace: under L = 1 an unoccluded diffuse point returns kd (∫cos/π = 1).
    // The floor's kd is (k, k, 1.05·k) and its Phong lobe is grey, so blue − red = 0.05·k
    // isolates the diffuse part; the lobe adds between 0 and ks = 0.08 on top. The
    // bottom-left pixel is floor far in front of the sphere.
    const SyntheticTransport t(64, 64, 32);
    const uint32_t p = 63 * 64;
    ASSERT_EQ(t.pixel(p).material, 1u);
    std::vector<Rgb> row(t.texelCount());
    t.readRow(p, row);
    DVec3 sum(0);
    for (const Rgb& v : row) sum += DVec3(v);
    const double kd = (sum.b - sum.r) / 0.05;
    // The sphere (radius 1, centre at distance d, 1/d above the floor's tangent plane in
    // cosine) hides a cap whose cosine-weighted solid angle is π·sin²θ·cosβ = π/d³: the
    // diffuse floor receives kd·(1 − 1/d³) of the furnace.
    const double d = glm::length(DVec3(t.pixel(p).position));
    const double visible = 1 - 1 / (d * d * d);
    EXPECT_TRUE(std::abs(kd - 0.45 * visible) < 0.005 || std::abs(kd - 0.25 * visible) < 0.005)
        << kd << " " << d;
    EXPECT_GT(sum.r - kd, 0.0);
    EXPECT_LT(sum.r - kd, 0.08);
    EXPECT_NEAR(sum.g, sum.r, 1e-6);
}

TEST(SyntheticTransport, SphereShadowsTheFloorBelowIt) {
    const SyntheticTransport t(64, 64, 16);
    // The pixel just below the sphere's silhouette on the image's vertical centre line is
    // floor right at the sphere's foot: the sphere hides a big cone of its sky.
    uint32_t foot = 0;
    for (int y = 63; y >= 0; --y)
        if (t.pixel(uint32_t(y * 64 + 32)).material == 1)
            foot = uint32_t(y * 64 + 32);
        else
            break;
    const uint32_t open = 63 * 64;
    std::vector<Rgb> a(t.texelCount()), b(t.texelCount());
    t.readRow(foot, a);
    t.readRow(open, b);
    int zeroA = 0, zeroB = 0;
    for (size_t j = 0; j < a.size(); ++j) {
        zeroA += a[j] == Rgb(0);
        zeroB += b[j] == Rgb(0);
    }
    EXPECT_GT(zeroA, zeroB + int(a.size()) / 20);
    // The sphere itself sees no light from below the horizon.
    const uint32_t centre = 32 * 64 + 32;
    ASSERT_EQ(t.pixel(centre).material, 0u);
    t.readRow(centre, a);
    const CubeGeometry& g = CubeGeometry::of(16);
    for (size_t j = 0; j < a.size(); ++j)
        if (g.directions[j].y < 0) ASSERT_EQ(a[j], Rgb(0));
}

TEST(SyntheticTransport, RowsNeedHundredsOfWaveletTerms) {
    // What makes it a fair stand-in for relight timing: at 6×32² most pixels have more than
    // 500 non-negligible wavelet coefficients, so a 500-term list is full.
    const SyntheticTransport t(16, 16, 32);
    CompressionSettings s;
    s.terms = 500;
    s.budget = TermBudget::PerPixel;
    const CompressedTransport c = compress(t, s);
    size_t full = 0;
    for (uint32_t p = 0; p < t.pixelCount(); ++p)
        full += c.view().offsets[p + 1] - c.view().offsets[p] == 496u;  // 494 details padded to 8
    EXPECT_GT(full, t.pixelCount() * 9 / 10);
}

}  // namespace
}  // namespace envy
