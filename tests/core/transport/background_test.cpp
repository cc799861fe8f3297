// The sharp background against the lookups it stands for, done directly per sub-sample.
#include <gtest/gtest.h>

#include <random>

#include "core/transport/background.h"
#include "core/transport/render_exact.h"
#include "core/util/error.h"

namespace envy {
namespace {

struct Fixture {
    Camera camera;
    InMemoryTransport transport{7, 5, 2};
    CubeMap env{8};
    ImageRgb image{7, 5};

    explicit Fixture(unsigned seed) {
        camera.width = 7;
        camera.height = 5;
        camera.fovYDeg = 70;
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> u(0.0f, 4.0f);
        for (size_t k = 0; k < env.texelCount(); ++k) env[k] = Rgb(u(rng), u(rng), u(rng));
        for (Rgb& p : image.pixels) p = Rgb(u(rng), u(rng), u(rng));
        // Coverage 0, ½, 1 in turn; the view direction through each pixel's centre.
        for (uint32_t p = 0; p < 35; ++p) {
            PixelSample& s = transport.pixelMut(p);
            s.coverage = float(p % 3) * 0.5f;
            s.viewDir = camera.rayDirection(float(p % 7) + 0.5f, float(p / 7) + 0.5f);
        }
    }
};

TEST(SharpBackground, IsTheDirectLookupPerSubSample) {
    const Fixture f(1);
    const CubeMap light = lightForTransport(f.env, 2);
    ImageRgb drawn = f.image;
    SharpBackground(f.transport, f.camera, 8).draw(drawn, f.env);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) {
            const uint32_t p = uint32_t(y * 7 + x);
            const PixelSample& s = f.transport.pixel(p);
            Rgb expected = f.image.at(x, y);
            if (s.coverage == 0) {
                expected = Rgb(0);
                for (int v = 0; v < 3; ++v)
                    for (int u = 0; u < 3; ++u)
                        expected += f.env.sampleBilinear(f.camera.rayDirection(x + (u + 0.5f) / 3, y + (v + 0.5f) / 3)) / 9.0f;
            } else if (s.coverage < 1) {
                expected += (1 - s.coverage) * (f.env.sampleBilinear(s.viewDir) - light.sampleNearest(s.viewDir));
            }
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(drawn.at(x, y)[c], expected[c], 1e-5f * (1 + std::abs(expected[c]))) << x << "," << y;
        }
}

TEST(SharpBackground, IsLinearInTheMapSoLayersMayBeDrawnApart) {
    const Fixture a(2), b(3);
    const SharpBackground bg(a.transport, a.camera, 8);
    ImageRgb da = a.image, db = b.image, sum = a.image;
    for (size_t p = 0; p < sum.pixels.size(); ++p) sum.pixels[p] += b.image.pixels[p];
    bg.draw(da, a.env);
    bg.draw(db, b.env);
    bg.draw(sum, a.env + b.env);
    for (size_t p = 0; p < sum.pixels.size(); ++p)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum.pixels[p][c], da.pixels[p][c] + db.pixels[p][c], 1e-4f) << p;
}

TEST(SharpBackground, RefusesSizesItWasNotMadeFor) {
    const Fixture f(4);
    const SharpBackground bg(f.transport, f.camera, 8);
    ImageRgb small(3, 3);
    EXPECT_THROW(bg.draw(small, f.env), Error);
    ImageRgb image = f.image;
    try {
        bg.draw(image, CubeMap(4));
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("4² per face, the lookups were made for 8²"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace envy
