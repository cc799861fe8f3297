// §3.2 brightness, contrast and rotation against their definitions.
#include "core/edit/edits.h"

#include <gtest/gtest.h>

#include "core/edit/selection.h"
#include "core/edit/warp.h"
#include "core/util/error.h"
#include "tests/core/edit/toy_scene.h"

namespace envy {
namespace {

constexpr int kImage = test::SphereHighlight::kImage, kEdit = test::SphereHighlight::kEdit;

/// The toy sphere's highlight selection and the pixels of its strokes.
struct Fixture : test::SphereHighlight {
    std::vector<uint32_t> inPx, outPx;
    Fixture() {
        inPx = rasterizeGroup(strokes, "in", kImage, kImage);
        outPx = rasterizeGroup(strokes, "out", kImage, kImage);
    }
    Rgb render(const Layers& l, const std::vector<uint32_t>& px) const {
        return test::meanOver(test::renderToy(*t, l.sum()), px);
    }
};

float maxRelDiff(const Rgb& a, const Rgb& b) {
    float w = 0;
    for (int c = 0; c < 3; ++c) w = std::max(w, std::abs(a[c] - b[c]) / std::max(std::abs(b[c]), 1e-20f));
    return w;
}

TEST(Brightness, ScalesTheTargetLayerOnly) {
    Fixture f;
    const Rgb alpha(2, 0.5f, 0);
    const Layers l = adjustBrightness(f.sel.layers, alpha);
    for (size_t k = 0; k < f.env.texelCount(); ++k) {
        EXPECT_EQ(l.foreground[k], f.sel.layers.foreground[k] * alpha);
        EXPECT_EQ(l.background[k], f.sel.layers.background[k]);
    }
    const Layers b = adjustBrightness(f.sel.layers, alpha, LayerTarget::Background);
    EXPECT_EQ(b.background[5], f.sel.layers.background[5] * alpha);
    EXPECT_EQ(b.foreground[5], f.sel.layers.foreground[5]);
}

TEST(Brightness, AlphaZeroRemovesTheFeature) {
    Fixture f;
    const Layers l = adjustBrightness(f.sel.layers, Rgb(0));
    EXPECT_EQ(luminance(l.foreground.integral()), 0.0f);
    const float before = luminance(f.render(f.sel.layers, f.inPx)), after = luminance(f.render(l, f.inPx));
    const float outLevel = luminance(f.render(f.sel.layers, f.outPx));
    EXPECT_GT(before, 5 * outLevel);  // the highlight stands out
    EXPECT_LT(after, 2 * outLevel);   // and is gone
}

TEST(Contrast, KeepsTheOutStrokeRenderedMean) {
    Fixture f;
    const Rgb before = f.render(f.sel.layers, f.outPx);
    Layers fgOnly = f.sel.layers, bgOnly = f.sel.layers;
    fgOnly.background = CubeMap(kEdit);
    bgOnly.foreground = CubeMap(kEdit);
    const Rgb F = f.render(fgOnly, f.outPx), B = f.render(bgOnly, f.outPx);
    // Within the bound α < 1 + B/F (the sun also lights the out stroke diffusely).
    const Rgb up = Rgb(1) + 0.8f * B / F;
    for (const Rgb alpha : {up, Rgb(0.25f), Rgb(0), Rgb(up.r, 0.7f, 0.5f * (1 + up.b))}) {
        const ContrastResult r = adjustContrast(f.sel.layers, alpha);
        EXPECT_FALSE(r.clamped);
        const Rgb after = f.render(r.layers, f.outPx);
        EXPECT_LT(maxRelDiff(after, before), 1e-4f) << alpha.r;
        // β = 1 + (1 − α)·∫Lf t̄out / ∫Lb t̄out, from independent renders of each layer.
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(r.beta[c], 1 + (1 - alpha[c]) * F[c] / B[c], 1e-4f * r.beta[c]);
        for (size_t k = 0; k < f.env.texelCount(); k += 13) {
            EXPECT_EQ(r.layers.foreground[k], f.sel.layers.foreground[k] * alpha);
            EXPECT_EQ(r.layers.background[k], f.sel.layers.background[k] * r.beta);
        }
    }
    // α = 0 removes the highlight while the out stroke stays put.
    const ContrastResult removed = adjustContrast(f.sel.layers, Rgb(0));
    EXPECT_LT(luminance(f.render(removed.layers, f.inPx)), 2 * luminance(before));
}

TEST(Contrast, ClampsBetaAndReportsTheBound) {
    Fixture f;
    Layers fgOnly = f.sel.layers, bgOnly = f.sel.layers;
    fgOnly.background = CubeMap(kEdit);
    bgOnly.foreground = CubeMap(kEdit);
    const Rgb F = f.render(fgOnly, f.outPx), B = f.render(bgOnly, f.outPx);
    ASSERT_GT(F.r, 0.0f);
    const float bound = 1 + B.r / F.r;
    const ContrastResult ok = adjustContrast(f.sel.layers, Rgb(0.99f * bound));
    EXPECT_NEAR(ok.alphaBound.r, bound, 1e-3f * bound);
    const ContrastResult r = adjustContrast(f.sel.layers, Rgb(2 * bound));
    EXPECT_TRUE(r.clamped);
    EXPECT_EQ(r.beta, Rgb(0));
    EXPECT_NE(r.note.find("bound"), std::string::npos) << r.note;
    Layers noContext = f.sel.layers;
    noContext.context.reset();
    EXPECT_THROW(adjustContrast(noContext, Rgb(2)), Error);
}

TEST(Rotation, By360DegreesIsTheIdentity) {
    Fixture f;
    for (const Vec3& deg : {Vec3(0, 360, 0), Vec3(360, 0, 0), Vec3(0, 0, -360), Vec3(360, 360, 360)}) {
        const CubeMap r = rotateMap(f.sel.layers.foreground, eulerXyzDegrees(deg));
        const float peak = f.sel.layers.foreground[f.sel.layers.foreground.texelIndexOf(f.sun)].r;
        for (size_t k = 0; k < r.texelCount(); ++k)
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(r[k][c], f.sel.layers.foreground[k][c], 1e-4f * peak);
    }
}

TEST(Rotation, MovesTheLightAndKeepsEnergy) {
    Fixture f;
    const Mat3 rot = eulerXyzDegrees(Vec3(17, -41, 23));
    const Layers l = rotateLayer(f.sel.layers, rot);
    const Rgb e0 = f.sel.layers.foreground.integral(), e1 = l.foreground.integral();
    EXPECT_LT(maxRelDiff(e1, e0), 1e-5f);
    EXPECT_EQ(l.background[3], f.sel.layers.background[3]);
    // The sun's centroid moves to R·sun.
    Vec3 centroid(0);
    for (size_t k = 0; k < l.foreground.texelCount(); ++k)
        centroid += l.foreground.direction(k) * l.foreground[k].r * l.foreground.solidAngle(k);
    EXPECT_GT(glm::dot(glm::normalize(centroid), rot * f.sun), std::cos(0.03f));
}

TEST(Rotation, QuarterTurnsPermuteTexelsExactly) {
    // A rotation by 90° about an axis maps the texel grid onto itself.
    CubeMap m(8);
    for (size_t k = 0; k < m.texelCount(); ++k) m[k] = Rgb(float(k % 17), float(k % 5), 1.0f + float(k % 3));
    const Mat3 rot = eulerXyzDegrees(Vec3(0, 90, 0));
    const CubeMap r = rotateMap(m, rot);
    for (size_t k = 0; k < m.texelCount(); ++k) {
        const Rgb expected = m[m.texelIndexOf(glm::transpose(rot) * m.direction(k))];
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(r[k][c], expected[c], 1e-4f * (1 + expected[c]));
    }
}

TEST(Rotation, NeverLosesAOneTexelSun) {
    // A single bright texel near a cube corner (small texels) rotated to a face centre
    // (large texels) is still there, in the right place, with its energy.
    const int n = 32;
    CubeMap m(n);
    const size_t src = m.texelIndexOf(glm::normalize(Vec3(1, 0.97f, 0.95f)));
    m[src] = Rgb(1000);
    const Vec3 from = m.direction(src), to = Vec3(0, 0, 1);
    const Mat3 rot = glm::mat3_cast(minimalRotation(from, to));
    const CubeMap r = rotateMap(m, rot);
    EXPECT_LT(maxRelDiff(r.integral(), m.integral()), 1e-5f);
    float best = 0;
    size_t at = 0;
    for (size_t k = 0; k < r.texelCount(); ++k)
        if (r[k].r > best) best = r[k].r, at = k;
    EXPECT_LT(angleBetween(r.direction(at), to), 2.5f * kPi / 2 / n);
}

}  // namespace
}  // namespace envy
