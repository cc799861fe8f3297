// §3.1 fill-in against a direct evaluation of its formula.
#include "core/edit/fill_in.h"

#include <gtest/gtest.h>

#include "core/edit/cube_topology.h"
#include "tests/core/edit/toy_scene.h"

namespace envy {
namespace {

/// A smooth background with two bright discs (one across a face edge) and the mask of
/// the discs, split as a selection would split it.
struct TwoSuns {
    CubeMap env, mask;
    Layers layers;
    Vec3 a = glm::normalize(Vec3(1, 0.98f, 0.3f)), b = glm::normalize(Vec3(-0.3f, -0.4f, -1));
    explicit TwoSuns(int n) : env(n), mask(n) {
        for (size_t k = 0; k < env.texelCount(); ++k) {
            const Vec3 d = env.direction(k);
            env[k] = Rgb(1.0f + 0.5f * d.y, 1.2f + 0.3f * d.x, 0.8f);
            const bool sel = glm::dot(d, a) > std::cos(0.35f) || glm::dot(d, b) > std::cos(0.25f);
            if (sel) {
                env[k] = Rgb(1000, 800, 600);
                mask[k] = Rgb(1);
            }
        }
        layers.foreground = CubeMap(n);
        layers.background = env;
        for (size_t k = 0; k < env.texelCount(); ++k)
            if (mask[k].r > 0) {
                layers.foreground[k] = env[k];
                layers.background[k] = Rgb(0);
            }
    }
};

TEST(FillIn, InterpolantIsThePapersFormula) {
    const int n = 12;
    TwoSuns s(n);
    const CubeMap hat = fillInInterpolant(s.env, s.mask);
    // Direct evaluation: components by flood fill, boundary = unselected neighbours,
    // L̂ = Σ L/sin / Σ 1/sin in double.
    std::vector<uint8_t> sel(s.env.texelCount());
    for (size_t k = 0; k < sel.size(); ++k) sel[k] = s.mask[k].r > 0;
    const Components comps = connectedComponents(n, sel);
    ASSERT_EQ(comps.count, 2);
    const CubeTopology& topo = CubeTopology::of(n);
    for (int32_t c = 0; c < comps.count; ++c) {
        std::vector<uint32_t> boundary;
        for (uint32_t k = 0; k < sel.size(); ++k)
            if (comps.label[k] == c)
                for (uint32_t m : topo.neighbours(k))
                    if (!sel[m] && std::find(boundary.begin(), boundary.end(), m) == boundary.end())
                        boundary.push_back(m);
        for (uint32_t k = 0; k < sel.size(); ++k) {
            if (comps.label[k] != c) continue;
            glm::dvec3 num(0);
            double den = 0;
            for (uint32_t m : boundary) {
                const double w = 1.0 / glm::length(glm::cross(glm::dvec3(s.env.direction(k)),
                                                              glm::dvec3(s.env.direction(m))));
                num += w * glm::dvec3(s.env[m]);
                den += w;
            }
            for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(hat[k][ch], num[ch] / den, 1e-5 * num[ch] / den);
        }
    }
    for (size_t k = 0; k < sel.size(); ++k)
        if (!sel[k]) EXPECT_EQ(hat[k], Rgb(0));
}

TEST(FillIn, KeepsTheSumExactAndFillsBelowL) {
    TwoSuns s(16);
    const Layers f = fillIn(s.layers, s.mask);
    for (size_t k = 0; k < s.env.texelCount(); ++k)
        for (int c = 0; c < 3; ++c) {
            ASSERT_EQ(f.foreground[k][c] + f.background[k][c], s.env[k][c]);
            EXPECT_LE(f.background[k][c], s.env[k][c]);
            EXPECT_GE(f.foreground[k][c], 0.0f);
            if (s.mask[k][c] == 0) {
                EXPECT_EQ(f.background[k][c], s.env[k][c]);  // outside the selection nothing moves
            }
        }
}

/// Relative steps of the filled background between selected texels and their unselected
/// neighbours (sorted), and the same for the unfilled background.
std::pair<std::vector<double>, std::vector<double>> rimSteps(int n) {
    TwoSuns s(n);
    const Layers f = fillIn(s.layers, s.mask);
    const CubeTopology& topo = CubeTopology::of(n);
    std::vector<double> filled, hole;
    for (uint32_t k = 0; k < s.env.texelCount(); ++k) {
        if (s.mask[k].r == 0) continue;
        for (uint32_t m : topo.neighbours(k)) {
            if (s.mask[m].r > 0) continue;
            filled.push_back(std::abs(f.background[k].r - f.background[m].r) / f.background[m].r);
            hole.push_back(std::abs(s.layers.background[k].r - s.layers.background[m].r) /
                           s.layers.background[m].r);
        }
    }
    std::sort(filled.begin(), filled.end());
    std::sort(hole.begin(), hole.end());
    return {filled, hole};
}

TEST(FillIn, IsContinuousAtTheComponentBoundary) {
    // A constant background is filled exactly: no step at all at the rim.
    {
        const int n = 24;
        CubeMap env(n, Rgb(2, 3, 4)), mask(n);
        Layers l;
        l.foreground = CubeMap(n);
        l.background = env;
        for (size_t k = 0; k < env.texelCount(); ++k)
            if (glm::dot(env.direction(k), glm::normalize(Vec3(1, 0.98f, 0.3f))) > std::cos(0.35f)) {
                env[k] = Rgb(1000);
                mask[k] = Rgb(1);
                l.foreground[k] = env[k];
                l.background[k] = Rgb(0);
            }
        const Layers f = fillIn(l, mask);
        for (size_t k = 0; k < env.texelCount(); ++k)
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(f.background[k][c], float(c + 2), 1e-5f * float(c + 2));
    }
    // Over a gradient (±15% across each hole) the unfilled rim is a full jump; filled,
    // the step is a fraction of the background's own variation around the hole and
    // shrinks as the resolution grows. (It does not vanish on a grid: the paper's 1/sin
    // weights make the nearest boundary texels dominate only logarithmically.)
    const auto [filled32, hole32] = rimSteps(32);
    EXPECT_DOUBLE_EQ(hole32.front(), 1.0);
    EXPECT_LT(filled32[filled32.size() / 2], 0.05);
    EXPECT_LT(filled32.back(), 0.1);
    const auto [filled16, hole16] = rimSteps(16);
    const auto [filled64, hole64] = rimSteps(64);
    EXPECT_LT(filled64[filled64.size() / 2], 0.85 * filled16[filled16.size() / 2]);
    EXPECT_LT(filled64.back(), 0.7 * filled16.back());
}

TEST(FillIn, PerChannelMasksFillTheirOwnChannels) {
    TwoSuns s(12);
    // Select only the red channel of the first disc.
    CubeMap mask(12);
    Layers l;
    l.foreground = CubeMap(12);
    l.background = s.env;
    for (size_t k = 0; k < s.env.texelCount(); ++k)
        if (glm::dot(s.env.direction(k), s.a) > std::cos(0.35f)) {
            mask[k] = Rgb(1, 0, 0);
            l.foreground[k].r = s.env[k].r;
            l.background[k].r = 0;
        }
    const Layers f = fillIn(l, mask);
    for (size_t k = 0; k < s.env.texelCount(); ++k) {
        EXPECT_EQ(f.foreground[k].g, 0.0f);
        EXPECT_EQ(f.foreground[k].b, 0.0f);
        if (mask[k].r > 0) EXPECT_GT(f.background[k].r, 0.3f);
    }
}

}  // namespace
}  // namespace envy
