#include "core/transport/pixel_lighting.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/transport/render_exact.h"
#include "core/util/error.h"

namespace envy {
namespace {

/// A 3×2 image over a 4² light with random rows (some texels black).
InMemoryTransport randomTransport(std::mt19937& rng) {
    InMemoryTransport t(3, 2, 4);
    std::uniform_real_distribution<float> u(0, 1);
    for (uint32_t p = 0; p < t.pixelCount(); ++p)
        for (Rgb& v : t.row(p)) v = u(rng) < 0.3f ? Rgb(0) : Rgb(u(rng), u(rng), u(rng));
    return t;
}

TEST(PixelLighting, TheSharesAreTheRowTimesTheMapAndTheTopOnesAreTheLargest) {
    std::mt19937 rng(7);
    const InMemoryTransport t = randomTransport(rng);
    CubeMap light(4);
    std::uniform_real_distribution<float> u(0, 3);
    for (size_t k = 0; k < light.texelCount(); ++k) light[k] = Rgb(u(rng), u(rng), u(rng));
    const ImageRgb exact = renderExact(t, light);
    for (uint32_t p = 0; p < t.pixelCount(); ++p) {
        const PixelLighting l = pixelLighting(t, light, p, 5);
        // B_p as the exact renderer computes it.
        EXPECT_NEAR(glm::distance(l.value, exact.pixels[p]), 0, 1e-4f * luminance(exact.pixels[p]));
        // Brute force: every texel's luminance share, sorted.
        std::vector<std::pair<float, uint32_t>> all;
        for (uint32_t j = 0; j < t.texelCount(); ++j) {
            const float c = luminance(t.row(p)[j] * light[j]);
            if (c > 0) all.emplace_back(c / luminance(exact.pixels[p]), j);
        }
        std::sort(all.begin(), all.end(), [](auto a, auto b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
        EXPECT_EQ(l.litTexels, all.size());
        ASSERT_EQ(l.top.size(), 5u);
        float sum = 0;
        for (size_t i = 0; i < 5; ++i) {
            EXPECT_EQ(l.top[i].texel, all[i].second);
            EXPECT_NEAR(l.top[i].share, all[i].first, 1e-5);
            EXPECT_EQ(l.top[i].direction, light.direction(all[i].second));
            sum += all[i].first;
        }
        EXPECT_NEAR(l.topShare, sum, 1e-5);
        double everything = 0;
        for (const auto& a : all) everything += a.first;
        EXPECT_NEAR(everything, 1.0, 1e-4);  // the shares of all texels make the pixel
    }
}

TEST(PixelLighting, ABlackPixelHasNoSharesAndBadInputIsRefused) {
    InMemoryTransport t(2, 1, 2);
    const CubeMap light(2, Rgb(1));
    const PixelLighting l = pixelLighting(t, light, 1, 3);
    EXPECT_TRUE(l.top.empty());
    EXPECT_EQ(l.value, Rgb(0));
    EXPECT_THROW(pixelLighting(t, light, 2, 3), Error);           // outside the image
    EXPECT_THROW(pixelLighting(t, CubeMap(4, Rgb(1)), 0, 3), Error);  // wrong resolution
}

}  // namespace
}  // namespace envy
