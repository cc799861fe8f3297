// The exact render T·L against the independent Monte Carlo renderer, and renderExactRows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/envmap/envmap_io.h"
#include "core/transport/precompute.h"
#include "core/transport/render_exact.h"
#include "core/transport/render_mc.h"
#include "transport_test_util.h"

namespace envy {
namespace {

using test::diffuse;
using test::phong;

struct Agreement {
    double withinFraction;  ///< pixels with |Δ| ≤ 4σ + tolerance, every channel
    double meanRelative;    ///< Σ|Δ| / Σ B_mc over pixels and channels
    double bias;            ///< Σ Δ / Σ B_mc
    std::string failures;   ///< the first few pixels outside, for the failure message
};

/// \p absTol is the part of the difference that is not noise: the transport's visibility is
/// one ray per texel, so a pixel whose texels are partly shadowed differs from the true
/// (MC) visibility by a fraction of one texel's light.
Agreement compare(const ImageRgb& exact, const MonteCarloImage& mc, double absTol) {
    size_t within = 0;
    std::string failures;
    double absSum = 0, sum = 0, signedSum = 0;
    for (size_t p = 0; p < exact.pixels.size(); ++p) {
        bool ok = true;
        for (int c = 0; c < 3; ++c) {
            const double d = double(exact.pixels[p][c]) - double(mc.image.pixels[p][c]);
            ok &= std::abs(d) <= 4.0 * mc.standardError.pixels[p][c] + absTol;
            absSum += std::abs(d);
            signedSum += d;
            sum += mc.image.pixels[p][c];
        }
        within += ok;
        if (!ok && p + 1 - within <= 5) {  // the first five failures
            char buf[160];
            std::snprintf(buf, sizeof buf, "pixel %zu: exact %.4g mc %.4g ± %.2g (green); ", p,
                          exact.pixels[p].g, mc.image.pixels[p].g, mc.standardError.pixels[p].g);
            failures += buf;
        }
    }
    return {double(within) / double(exact.pixels.size()), absSum / sum, signedSum / sum, failures};
}

/// Glossy sphere (e = 60) over a diffuse ground: highlights, shadow, sky-lit ground.
Scene glossyScene(int faceRes) {
    return test::sphereScene(16, faceRes, 4, phong(Rgb(0.25f, 0.2f, 0.15f), Rgb(0.5f), 60), true,
                             diffuse(Rgb(0.45f, 0.5f, 0.4f)));
}

void expectAgreement(const Scene& scene, const CubeMap& env, double absTolFraction) {
    const int n = scene.transport.lightFaceRes;
    const auto t = precomputeInMemory(scene);
    const CubeMap light = lightForTransport(env, n);
    const ImageRgb exact = renderExact(*t, env);
    const RayTracer tracer(scene);
    MonteCarloOptions opt;
    opt.samplesPerSubpixel = 512;
    const MonteCarloImage mc = renderMonteCarlo(scene, tracer, light, opt);
    double mean = 0;
    for (const Rgb& v : mc.image.pixels) mean += average(v);
    mean /= double(mc.image.pixels.size());
    const Agreement a = compare(exact, mc, absTolFraction * mean);
    EXPECT_GE(a.withinFraction, 0.99) << a.failures;
    EXPECT_LT(a.meanRelative, 0.02);
    EXPECT_LT(std::abs(a.bias), 0.01);
    // The comparison has teeth: the same test against a render lit by a slightly turned
    // map (texels shifted by one) fails.
    CubeMap shifted(n);
    for (size_t k = 0; k < shifted.texelCount(); ++k) shifted[k] = light[(k + 1) % light.texelCount()];
    const Agreement wrong = compare(renderExact(*t, shifted), mc, absTolFraction * mean);
    EXPECT_GT(wrong.meanRelative, 0.02);
}

// N = 32, as the demo. At N = 8 the sphere's points see the bright horizon of the map just
// above the ground's far edge, 3° below the horizontal: a quarter of the first texel row
// below the horizon, whose centre ray hits the ground. One visibility ray per texel misses
// that light (≈10% on pixels facing a sunset, measured); at N = 32 that row is ~3° tall
// and its centre ray sees what most of it sees.
TEST(RenderExact, AgreesWithMonteCarloUnderASyntheticSky) {
    expectAgreement(glossyScene(32), test::syntheticSky(32), 0.01);
}

TEST(RenderExact, AgreesWithMonteCarloUnderARealHdri) {
    const std::string path = std::string(ENVY_SAMPLES_DIR) + "/hdri/sunset.exr";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "sample HDRI not installed: " << path;
    expectAgreement(glossyScene(32), loadEnvMap(path, 64), 0.01);
}

TEST(RenderExact, BoxFiltersFinerMaps) {
    // A constant map at any finer resolution renders as the constant at N.
    const Scene scene = test::sphereScene(8, 4, 1, diffuse(Rgb(0.5f)));
    const auto t = precomputeInMemory(scene);
    const ImageRgb a = renderExact(*t, CubeMap(16, Rgb(2.0f)));
    const ImageRgb b = renderExact(*t, CubeMap(4, Rgb(2.0f)));
    for (size_t p = 0; p < a.pixels.size(); ++p)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.pixels[p][c], b.pixels[p][c], 1e-5f);
    const CubeMap sky = test::syntheticSky(16);
    EXPECT_NEAR(average(lightForTransport(sky, 4).integral()), average(sky.integral()), 1e-4);
}

TEST(RenderExact, RowsMatchTheFullRender) {
    const Scene scene = glossyScene(8);
    const auto t = precomputeInMemory(scene);
    const CubeMap sky = test::syntheticSky(8);
    const ImageRgb img = renderExact(*t, sky);
    const std::vector<uint32_t> pixels = {0, 17, 100, 255, 136};
    const std::vector<Rgb> rows = renderExactRows(*t, sky, pixels);
    for (size_t i = 0; i < pixels.size(); ++i) EXPECT_EQ(rows[i], img.pixels[pixels[i]]);
    EXPECT_THROW(renderExactRows(*t, test::syntheticSky(4), pixels), Error);
    const std::vector<uint32_t> outside = {256};
    EXPECT_THROW(renderExactRows(*t, sky, outside), Error);
}

TEST(RenderMonteCarlo, WhiteFurnaceWithinItsErrorBars) {
    // Constant L = 1, diffuse sphere: every hit estimates the albedo, every miss is 1.
    const Rgb albedo(0.3f, 0.6f, 0.9f);
    const Scene scene = test::sphereScene(12, 4, 1, diffuse(albedo));
    const RayTracer tracer(scene);
    MonteCarloOptions opt;
    opt.samplesPerSubpixel = 64;
    const MonteCarloImage mc = renderMonteCarlo(scene, tracer, CubeMap(4, Rgb(1.0f)), opt);
    int within = 0, hits = 0;
    DVec3 hitMean(0);
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 12; ++x) {
            const size_t p = size_t(y * 12 + x);
            const bool hit =
                tracer.intersect(Ray{scene.camera.eye, scene.camera.rayDirection(x + 0.5f, y + 0.5f)}).valid;
            const Rgb expect = hit ? albedo : Rgb(1.0f);
            bool ok = true;
            for (int c = 0; c < 3; ++c)
                ok &=
                    std::abs(mc.image.pixels[p][c] - expect[c]) <= 4 * mc.standardError.pixels[p][c] + 1e-3f;
            within += ok;
            if (hit) {
                ++hits;
                hitMean += DVec3(mc.image.pixels[p]);
            } else {
                EXPECT_EQ(mc.image.pixels[p], Rgb(1.0f));
                EXPECT_EQ(mc.standardError.pixels[p], Rgb(0.0f));
            }
        }
    EXPECT_GE(within, 142);  // 99% of 144
    ASSERT_GT(hits, 30);
    hitMean /= double(hits);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(hitMean[c], albedo[c], 0.01 * albedo[c]);
    EXPECT_GT(mc.occlusionRays, 0u);
    opt.samplesPerSubpixel = 0;
    EXPECT_THROW(renderMonteCarlo(scene, tracer, CubeMap(4, Rgb(1.0f)), opt), Error);
}

}  // namespace
}  // namespace envy
