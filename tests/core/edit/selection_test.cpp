// §3.1 selection against its equations on synthetic transport.
#include "core/edit/selection.h"

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "tests/core/edit/toy_scene.h"

namespace envy {
namespace {

using test::dab;

constexpr int kImage = 32, kLight = 8, kEdit = 16;

struct SunOnSphere {
    Vec3 sun = glm::normalize(Vec3(0.3f, 0.4f, 1.0f));
    std::unique_ptr<InMemoryTransport> t;
    CubeMap env;
    StrokeSet strokes;
    SunOnSphere(Rgb sunColour = Rgb(200), int light = kLight, int edit = kEdit, int image = kImage) {
        test::ToyMaterial m{0.3f, 0.6f, 60.0f};
        t = test::sphereScene(image, light, m);
        env = test::sunMap(edit, sun, 8.0f, sunColour, Rgb(0.5f));
        const Vec3 half = glm::normalize(sun + Vec3(0, 0, 1));  // highlight normal
        strokes.in = {dab(test::spherePixelOf(half, image), 1.5f)};
        strokes.out = {dab(test::spherePixelOf(glm::normalize(Vec3(-0.5f, -0.3f, 0.8f)), image), 2.0f)};
    }
};

void expectExactSplit(const Selection& s, const CubeMap& env) {
    for (size_t k = 0; k < env.texelCount(); ++k)
        for (int c = 0; c < 3; ++c)
            ASSERT_EQ(s.layers.foreground[k][c] + s.layers.background[k][c], env[k][c]);
}

TEST(Selection, SunHighlightSelectsTheSun) {
    SunOnSphere s;
    SelectOptions o;
    o.meanAlbedo = 0.9f;
    const Selection sel = selectFeature(s.env, *s.t, s.strokes, o);
    expectExactSplit(sel, s.env);
    EXPECT_EQ(sel.layers.context->kind, FeatureKind::Highlight);
    double sunEnergy = 0, fgEnergy = 0;
    const float cosR = std::cos(8.0f * kPi / 180);
    for (size_t k = 0; k < s.env.texelCount(); ++k) {
        const bool sun = glm::dot(s.env.direction(k), s.sun) >= cosR;
        if (sun) EXPECT_EQ(sel.mask[k], Rgb(1)) << "sun texel " << k << " not selected";
        fgEnergy += sel.layers.foreground[k].r * s.env.solidAngle(k);
        if (sun) sunEnergy += sel.layers.foreground[k].r * s.env.solidAngle(k);
        // Δ is the paper's L·t̄_in − L·t̄_out, per channel.
        const Rgb d =
            s.env[k] * sel.layers.context->in.density[k] - s.env[k] * sel.layers.context->out.density[k];
        EXPECT_EQ(sel.delta[k], d);
        // Selected exactly where Δ > ε.
        EXPECT_EQ(sel.mask[k].g > 0, d.g > sel.layers.context->epsilon);
    }
    EXPECT_GT(sunEnergy / fgEnergy, 0.95);
    EXPECT_GT(sel.selectedTexels, 0u);
    // ε = 0.2·L̄·ρ̄.
    EXPECT_FLOAT_EQ(sel.layers.context->epsilon, 0.2f * s.env.meanIntensity() * 0.9f);
}

TEST(Selection, ShadowSelectsTheOccludedRegion) {
    const Vec3 c(0, 0.5f, 0);
    const float r = 0.3f;
    const Vec3 sun = glm::normalize(Vec3(0.5f, 1.0f, 0.2f));
    auto t = test::groundScene(kImage, kLight, c, r);
    const CubeMap env = test::sunMap(kEdit, sun, 10.0f, Rgb(100), Rgb(1));
    // The shadow's centre: c projected along −sun onto y = 0.
    const Vec3 shadow = c - sun * (c.y / sun.y);
    StrokeSet strokes;
    strokes.in = {dab(test::groundPixelOf(shadow.x, shadow.z, kImage), 1.5f)};
    strokes.out = {dab(test::groundPixelOf(shadow.x - 0.6f, shadow.z + 0.4f, kImage), 2.0f)};
    SelectOptions o;
    o.meanAlbedo = 0.6f;
    const Selection sel = selectFeature(env, *t, strokes, o);
    expectExactSplit(sel, env);
    EXPECT_EQ(sel.layers.context->kind, FeatureKind::Shadow);  // auto: the in stroke is darker
    const float cosR = std::cos(10.0f * kPi / 180);
    for (size_t k = 0; k < env.texelCount(); ++k) {
        const Vec3 d = env.direction(k);
        if (glm::dot(d, sun) >= cosR) EXPECT_EQ(sel.mask[k], Rgb(1)) << "sun texel " << k;
        if (sel.mask[k].r > 0) {
            // Every selected direction is blocked by the occluder from the shadow's centre.
            const Vec3 oc = shadow - c;
            const float b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - r * r);
            EXPECT_GT(disc, -0.05f) << "selected direction not toward the occluder";
            EXPECT_LT(b, 0.0f);
        }
    }
}

TEST(Selection, EpsilonIsPerSteradianAndResolutionIndependent) {
    // Constant map L̄ = 1, diffuse kd: Δ(ω) = kd/π·(cos θ_in − cos θ_out), so with
    // ε = 0.2·L̄·ρ̄ (ρ̄ = kd) the selected solid angle is {ω : (c_in − c_out)/π > 0.2}.
    const Vec3 nIn = glm::normalize(Vec3(0.6f, 0.3f, 0.74f)),
               nOut = glm::normalize(Vec3(-0.5f, -0.2f, 0.84f));
    double expected = 0;
    {
        const CubeGeometry& g = CubeGeometry::of(128);
        for (size_t k = 0; k < g.directions.size(); ++k) {
            const float ci = std::max(0.0f, glm::dot(nIn, g.directions[k])),
                        co = std::max(0.0f, glm::dot(nOut, g.directions[k]));
            if ((ci - co) / kPi > 0.2f) expected += g.solidAngles[k];
        }
    }
    ASSERT_GT(expected, 0.3);
    for (auto [light, edit] : {std::pair{8, 16}, std::pair{16, 32}, std::pair{8, 32}}) {
        test::ToyMaterial m{0.7f, 0, 1};
        auto t = test::sphereScene(48, light, m, 2);
        StrokeSet s;
        const Vec2 pin = test::spherePixelOf(nIn, 48), pout = test::spherePixelOf(nOut, 48);
        s.in = {dab(Vec2(std::floor(pin.x) + 0.5f, std::floor(pin.y) + 0.5f), 0.6f)};
        s.out = {dab(Vec2(std::floor(pout.x) + 0.5f, std::floor(pout.y) + 0.5f), 0.6f)};
        SelectOptions o;
        o.meanAlbedo = 0.7f;
        o.kind = FeatureKind::Highlight;
        const CubeMap env(edit, Rgb(1));
        const Selection sel = selectFeature(env, *t, s, o);
        double got = 0;
        for (size_t k = 0; k < env.texelCount(); ++k) got += sel.mask[k].r * env.solidAngle(k);
        EXPECT_NEAR(got, expected, 0.12 * expected) << "light " << light << " edit " << edit;
        // Scaling ε scales the threshold: a larger ε selects strictly less.
        o.epsScale = 1.3f;
        const Selection tighter = selectFeature(env, *t, s, o);
        EXPECT_LT(tighter.selectedTexels, sel.selectedTexels);
    }
}

TEST(Selection, LuminanceModeHasOneMaskPerTexel) {
    SunOnSphere s(Rgb(300, 30, 0));  // a sun without blue
    SelectOptions o;
    o.meanAlbedo = 0.9f;
    o.channels = ChannelMode::Rgb;
    const Selection rgb = selectFeature(s.env, *s.t, s.strokes, o);
    o.channels = ChannelMode::Luminance;
    const Selection lum = selectFeature(s.env, *s.t, s.strokes, o);
    expectExactSplit(lum, s.env);
    bool channelsDiffer = false;
    for (size_t k = 0; k < s.env.texelCount(); ++k) {
        EXPECT_EQ(lum.mask[k].r, lum.mask[k].g);
        EXPECT_EQ(lum.mask[k].g, lum.mask[k].b);
        EXPECT_EQ(lum.mask[k].r > 0, luminance(lum.delta[k]) > lum.layers.context->epsilon);
        channelsDiffer |= rgb.mask[k].r != rgb.mask[k].b;
    }
    EXPECT_TRUE(channelsDiffer);  // per channel, the sun's missing blue is not selected
    EXPECT_LT(rgb.selectedPerChannel[2], rgb.selectedPerChannel[0]);
}

TEST(Selection, EmptySelectionIsExplained) {
    SunOnSphere s;
    s.strokes.out = s.strokes.in;  // both strokes on the same feature
    SelectOptions o;
    o.meanAlbedo = 0.9f;
    try {
        selectFeature(s.env, *s.t, s.strokes, o);
        FAIL() << "an empty selection must not be returned";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("empty selection"), std::string::npos) << m;
        EXPECT_NE(m.find("lit by the same region of the environment map"), std::string::npos) << m;
    }
}

TEST(Selection, ExplicitKindAndOptionErrors) {
    SunOnSphere s;
    SelectOptions o;
    o.meanAlbedo = 0.9f;
    o.kind = FeatureKind::Shadow;  // wrong kind for a highlight: −Δ > ε, the out stroke's lobe
    const Selection sel = selectFeature(s.env, *s.t, s.strokes, o);
    for (size_t k = 0; k < s.env.texelCount(); ++k)
        EXPECT_EQ(sel.mask[k].r > 0, -sel.delta[k].r > sel.layers.context->epsilon);
    o.meanAlbedo = 0;
    EXPECT_THROW(selectFeature(s.env, *s.t, s.strokes, o), Error);
    o.meanAlbedo = 0.5f;
    EXPECT_THROW(selectFeature(CubeMap(kEdit), *s.t, s.strokes, o), Error);  // black map
    StrokeSet bad = s.strokes;
    bad.in[0].points[0] = Vec2(1000, 3);
    EXPECT_THROW(selectFeature(s.env, *s.t, bad, o), Error);
}

TEST(Selection, RowsMatchTheStoreAverage) {
    SunOnSphere s;
    const auto px = rasterizeGroup(s.strokes, "in", kImage, kImage);
    const StrokeTransport st = averageTransport(*s.t, px, kEdit);
    for (size_t j = 0; j < st.rows.size(); j += 7) {
        double sum = 0;
        for (uint32_t p : px) sum += s.t->row(p)[j].g;
        EXPECT_NEAR(st.rows[j].g, sum / px.size(), 1e-6 + 1e-5 * std::abs(sum / px.size()));
    }
    // The density integrates back to the rows' total (upsampling keeps ∫t dω closely).
    const Rgb integral = st.density.integral();
    double rows = 0;
    for (const Rgb& r : st.rows) rows += r.g;
    EXPECT_NEAR(integral.g, rows, 0.03 * rows);
}

}  // namespace
}  // namespace envy
