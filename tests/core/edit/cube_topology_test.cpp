// Cube adjacency across face edges, seamless bilinear taps, components, tiles.
#include "core/edit/cube_topology.h"

#include <gtest/gtest.h>

#include <set>

namespace envy {
namespace {

TEST(CubeTopology, NeighboursAreSymmetricAndOneTexelAway) {
    for (int n : {1, 2, 5, 8}) {
        const CubeTopology& t = CubeTopology::of(n);
        const auto& dirs = CubeGeometry::of(n).directions;
        for (uint32_t k = 0; k < t.texelCount(); ++k) {
            std::set<uint32_t> distinct;
            for (uint32_t m : t.neighbours(k)) {
                ASSERT_NE(m, k) << "n=" << n;
                distinct.insert(m);
                const auto& back = t.neighbours(m);
                EXPECT_TRUE(std::find(back.begin(), back.end(), k) != back.end()) << "n=" << n << " k=" << k;
                // Adjacent texel centres are at most ~one texel apart (≤ 90°/n·1.3 incl. edges).
                if (n > 1) EXPECT_LT(angleBetween(dirs[k], dirs[m]), 1.3f * kPi / 2 / n + 1e-4f);
            }
            EXPECT_EQ(distinct.size(), 4u);
        }
    }
}

TEST(CubeTopology, BilinearAtCentreIsTheTexel) {
    const CubeTopology& t = CubeTopology::of(8);
    const auto& dirs = CubeGeometry::of(8).directions;
    for (uint32_t k = 0; k < t.texelCount(); ++k) {
        const BilinearTaps taps = t.bilinear(dirs[k]);
        float wk = 0;
        for (int q = 0; q < 4; ++q)
            if (taps.index[q] == k) wk += taps.weight[q];
        EXPECT_NEAR(wk, 1.0f, 1e-4f);
    }
}

TEST(CubeTopology, BilinearIsSeamlessAcrossEdges) {
    // Interpolating a smooth function from texel centres: small error everywhere, including
    // along face edges and near corners, and continuous across edges.
    const int n = 16;
    const CubeTopology& t = CubeTopology::of(n);
    const auto& dirs = CubeGeometry::of(n).directions;
    const Vec3 axis = glm::normalize(Vec3(0.3f, 0.8f, -0.5f));
    auto f = [&](const Vec3& d) { return 1.0f + glm::dot(d, axis); };
    auto interp = [&](const Vec3& d) {
        const BilinearTaps tp = t.bilinear(d);
        float s = 0, w = 0;
        for (int q = 0; q < 4; ++q) {
            s += tp.weight[q] * f(dirs[tp.index[q]]);
            w += tp.weight[q];
        }
        EXPECT_NEAR(w, 1.0f, 1e-5f);
        return s;
    };
    float worst = 0;
    for (int s = 0; s < 20000; ++s) {
        // Deterministic quasi-random directions.
        const float u = std::fmod(s * 0.7548776662f, 1.0f), v = std::fmod(s * 0.5698402910f, 1.0f);
        const float z = 2 * u - 1, phi = 2 * kPi * v, r = std::sqrt(1 - z * z);
        const Vec3 d(r * std::cos(phi), r * std::sin(phi), z);
        worst = std::max(worst, std::abs(interp(d) - f(d)));
    }
    EXPECT_LT(worst, 0.02f);  // texel spacing ~0.1 rad: linear data interpolates closely
    // Continuity: points just either side of an edge of +X (a = 1) agree.
    for (float b = -0.95f; b < 0.95f; b += 0.1f) {
        const Vec3 inside = glm::normalize(Vec3(1, 1 - 1e-4f, b)),
                   outside = glm::normalize(Vec3(1 - 1e-4f, 1, b));
        EXPECT_NEAR(interp(inside), interp(outside), 2e-3f) << b;
    }
}

TEST(CubeTopology, ComponentsJoinAcrossFaceEdgesAndCorners) {
    const int n = 8;
    const auto& dirs = CubeGeometry::of(n).directions;
    std::vector<uint8_t> sel(dirs.size(), 0);
    const Vec3 corner = glm::normalize(Vec3(1, 1, 1)), other = glm::normalize(Vec3(-1, -0.2f, 0.1f));
    for (size_t k = 0; k < dirs.size(); ++k)
        sel[k] = glm::dot(dirs[k], corner) > std::cos(0.5f) || glm::dot(dirs[k], other) > std::cos(0.3f);
    const Components c = connectedComponents(n, sel);
    EXPECT_EQ(c.count, 2);
    std::set<Face> cornerFaces;
    for (size_t k = 0; k < dirs.size(); ++k) {
        EXPECT_EQ(c.label[k] >= 0, bool(sel[k]));
        if (glm::dot(dirs[k], corner) > std::cos(0.5f)) {
            EXPECT_EQ(c.label[k], c.label[CubeTopology::of(n).texelOf(corner)]);
            cornerFaces.insert(Face(k / (n * n)));
        }
    }
    EXPECT_EQ(cornerFaces.size(), 3u);  // the cap spans the three faces at the corner
}

TEST(CubeTiles, FloodFindsEveryTileWithinAnAngle) {
    const CubeTiles& tiles = CubeTiles::of(16);
    std::vector<uint32_t> out, stamp(tiles.tileCount(), 0);
    uint32_t gen = 0;
    for (const Vec3& axis : {Vec3(1, 1, 1), Vec3(0, 0, -1), Vec3(0.2f, -1, 0.9f)}) {
        for (float angle : {0.1f, 0.6f, 2.0f, 3.2f}) {
            const Cone c{glm::normalize(axis), 0.05f};
            out.clear();
            tiles.tilesNear(c, angle, out, stamp, ++gen);
            std::set<uint32_t> found(out.begin(), out.end());
            for (uint32_t t = 0; t < tiles.tileCount(); ++t) {
                const bool near =
                    angleBetween(c.axis, tiles.cone(t).axis) <= c.radius + angle + tiles.cone(t).radius;
                EXPECT_EQ(found.count(t) > 0, near) << "tile " << t << " angle " << angle;
            }
        }
    }
}

TEST(CubeTiles, TilesPartitionTheTexels) {
    for (int n : {1, 2, 6, 8}) {
        const CubeTiles& tiles = CubeTiles::of(n);
        std::vector<int> seen(6 * n * n, 0);
        for (uint32_t t = 0; t < tiles.tileCount(); ++t)
            for (uint32_t k : tiles.texels(t)) {
                ++seen[k];
                // Every texel lies inside its tile's cone.
                EXPECT_LE(angleBetween(tiles.cone(t).axis, CubeGeometry::of(n).directions[k]),
                          tiles.cone(t).radius);
            }
        for (int s : seen) EXPECT_EQ(s, 1);
    }
}

}  // namespace
}  // namespace envy
