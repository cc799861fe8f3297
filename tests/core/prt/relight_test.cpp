// Tests of core/prt/relight.cpp and relight_kernels.cpp: SIMD kernels against the scalar
// reference, layered relighting against relighting the summed map, light truncation,
// resampling, and the dense renderer against brute force and the transport module.
#include "core/prt/relight.h"

#include <gtest/gtest.h>

#include "core/envmap/convert.h"
#include "core/prt/dense_render.h"
#include "core/transport/render_exact.h"
#include "prt_test_util.h"

namespace envy {
namespace {

CompressionSettings withTerms(int k, RgbMode rgb = RgbMode::MaxChannel) {
    CompressionSettings s;
    s.terms = k;
    s.rgb = rgb;
    return s;
}

void expectImagesNear(const ImageRgb& a, const ImageRgb& b, float rel, const std::string& what) {
    ASSERT_EQ(a.pixels.size(), b.pixels.size()) << what;
    float peak = 0;
    for (const Rgb& c : b.pixels) peak = std::max({peak, std::abs(c.r), std::abs(c.g), std::abs(c.b)});
    for (size_t p = 0; p < a.pixels.size(); ++p)
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(a.pixels[p][c], b.pixels[p][c], rel * (std::abs(b.pixels[p][c]) + 1e-3f * peak))
                << what << " pixel " << p << " channel " << c;
}

TEST(Relight, SimdKernelsMatchScalar) {
    const int n = 16;
    auto t = test::lobeTransport(9, 7, n, 3);
    // Five different lights: exercises 1–4 layers per pass and the split into passes.
    std::vector<WaveletLight> lights;
    for (int i = 0; i < 5; ++i)
        lights.emplace_back(test::skyMap(n, Vec3(0.2f * i - 0.4f, 0.5f, 0.6f), 50.0f * (i + 1)));
    for (RgbMode mode : {RgbMode::MaxChannel, RgbMode::PerChannel}) {
        const CompressedTransport c = compress(*t, withTerms(77, mode));  // not a multiple of the steps
        for (size_t layers = 1; layers <= 5; ++layers) {
            std::vector<const WaveletLight*> ls;
            for (size_t i = 0; i < layers; ++i) ls.push_back(&lights[i]);
            std::vector<ImageRgb> ref(layers);
            relightInto(c, ls, ref, Kernel::Scalar);
            int tested = 0;
            for (Kernel k : {Kernel::Avx2, Kernel::Avx512, Kernel::Auto}) {
                if (!kernelAvailable(k)) continue;
                ++tested;
                std::vector<ImageRgb> out(layers);
                relightInto(c, ls, out, k);
                for (size_t l = 0; l < layers; ++l)
                    expectImagesNear(out[l], ref[l], 1e-5f,
                                     std::string(toString(k)) + " " + toString(mode) +
                                         " layers=" + std::to_string(layers) + " layer " + std::to_string(l));
            }
            EXPECT_GE(tested, 1);
        }
    }
}

TEST(Relight, ReportsTheKernelsThisCpuHas) {
    EXPECT_TRUE(kernelAvailable(Kernel::Scalar));
    EXPECT_TRUE(kernelAvailable(resolveKernel(Kernel::Auto)));
    EXPECT_NE(resolveKernel(Kernel::Auto), Kernel::Auto);
    if (kernelAvailable(Kernel::Avx512)) EXPECT_EQ(resolveKernel(Kernel::Auto), Kernel::Avx512);
        // -march=native builds on an AVX-512 machine must also pick the AVX-512 kernel at run time.
#if defined(__AVX512F__)
    EXPECT_TRUE(kernelAvailable(Kernel::Avx512));
#endif
    EXPECT_STREQ(toString(Kernel::Avx512), "avx512");
}

TEST(Relight, LayersRecomposeLikeTheSummedMap) {
    const int n = 8;
    auto t = test::lobeTransport(6, 6, n, 8);
    const CompressedTransport c = compress(*t, withTerms(60));
    // Foreground: the sun alone; background: everything else (L = Lf + Lb, §3).
    const CubeMap full = test::skyMap(n);
    const CubeMap noSun = test::skyMap(n, Vec3(0.3f, 0.6f, 0.74f), 0.0f);
    const CubeMap fg = full - noSun;
    const std::vector<CubeMap> layers = {fg, noSun};
    const LayeredImage li = relightLayers(c, layers, {"fg", "bg"});
    ASSERT_EQ(li.layerCount(), 2u);
    EXPECT_EQ(li.indexOf("bg"), 1u);
    expectImagesNear(li.sum(), relight(c, full), 1e-4f, "sum");
    // B = a·Bf + b·Bb equals relighting a·Lf + b·Lb, without another multiply.
    const Rgb a(2.0f, 1.5f, 0.5f), b(0.25f);
    const std::vector<Rgb> w = {a, b};
    expectImagesNear(li.compose(w), relight(c, fg * a + noSun * b), 1e-4f, "compose");
    const std::vector<float> wf = {3.0f, 0.0f};
    expectImagesNear(li.compose(wf), relight(c, fg * Rgb(3.0f)), 1e-4f, "compose scalar");
    try {
        li.indexOf("nope");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "prt: LayeredImage has no layer named 'nope'");
    }
    try {
        li.compose(std::vector<float>{1.0f});
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "prt: LayeredImage::compose: 1 weights for 2 layers");
    }
}

TEST(Relight, LightTruncationKeepsTheLargestTerms) {
    const int n = 16;
    const CubeMap sky = test::skyMap(n);
    const WaveletLight all(sky);
    const WaveletLight some(sky, 100);
    EXPECT_LE(some.nonZeroCount(), 106u);
    EXPECT_GE(some.nonZeroCount(), 100u);
    // Kept terms are unchanged; every dropped one is no larger than the smallest kept detail.
    float smallestKept = INFINITY, largestDropped = 0;
    for (size_t k = 0; k < all.size(); ++k) {
        const Rgb a = all.coefficient(k), s = some.coefficient(k);
        const float m = std::max({std::abs(a.r), std::abs(a.g), std::abs(a.b)});
        if (s != Rgb(0)) {
            EXPECT_EQ(s, a);
            if (k % size_t(n * n) != 0) smallestKept = std::min(smallestKept, m);
        } else {
            largestDropped = std::max(largestDropped, m);
        }
    }
    EXPECT_LE(largestDropped, smallestKept);
    // A constant map has nothing but scaling terms: unaffected by truncation.
    const WaveletLight grey(CubeMap(n, Rgb(1.0f)), 1);
    EXPECT_EQ(grey.nonZeroCount(), 6u);
    EXPECT_NEAR(grey.coefficient(0).r, float(n), 1e-5f);
}

TEST(Relight, ResamplesMapsToTheLightResolution) {
    const int n = 8;
    auto t = test::lobeTransport(3, 3, n, 2);
    const CompressedTransport c = compress(*t, withTerms(6 * n * n));
    const CubeMap fine = test::skyMap(4 * n);
    expectImagesNear(relight(c, fine), relight(c, WaveletLight(resample(fine, n))), 1e-6f, "resampled");
    try {
        relight(c, WaveletLight(fine));
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "prt: relight: light has face resolution 32, the transport 8");
    }
}

TEST(DenseRender, MatchesBruteForceAndTheTransportModule) {
    const int n = 8;
    auto t = test::lobeTransport(7, 5, n, 12);
    const CubeMap sky = test::skyMap(n), grey(n, Rgb(0.5f));
    const std::vector<CubeMap> maps = {sky, grey};
    DenseTiming timing;
    const std::vector<ImageRgb> imgs = renderDense(*t, maps, {}, &timing);
    ASSERT_EQ(imgs.size(), 2u);
    EXPECT_LT(test::relError(imgs[0], test::bruteForce(*t, sky)), 1e-6);
    EXPECT_LT(test::relError(imgs[1], test::bruteForce(*t, grey)), 1e-6);
    EXPECT_GE(timing.wallMs, timing.multiplyMs);
    // An independent implementation: the transport module's exact renderer.
    EXPECT_LT(relativeL2Error(imgs[0], renderExact(*t, sky)), 1e-5);
    EXPECT_EQ(relativeL2Error(imgs[0], imgs[0]), 0.0);
    EXPECT_THROW(relativeL2Error(imgs[0], ImageRgb(1, 1)), Error);
}

}  // namespace
}  // namespace envy
