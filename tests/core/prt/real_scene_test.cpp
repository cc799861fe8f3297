// The PRT path on a ray-traced transport: a glossy sphere on a diffuse plane, precomputed
// by core/transport into its disk cache (TransportCache), compressed, cached and relit,
// against the transport module's exact renderer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/prt/dense_render.h"
#include "core/prt/prt_cache.h"
#include "core/prt/relight.h"
#include "core/scene/primitives.h"
#include "core/transport/render_exact.h"
#include "core/transport/transport_cache.h"
#include "prt_test_util.h"

namespace envy {
namespace {

namespace fs = std::filesystem;

Scene sphereOnPlane() {
    Scene s;
    s.camera.eye = Vec3(0, 1.2f, 3.0f);
    s.camera.target = Vec3(0, 0.35f, 0);
    s.camera.width = 20;
    s.camera.height = 16;
    s.transport.lightFaceRes = 8;
    s.transport.samplesPerPixel = 4;
    Material glossy;
    glossy.kd = Rgb(0.6f, 0.4f, 0.25f);
    glossy.ks = Rgb(0.3f);
    glossy.exponent = 60;
    addShape(s, "sphere", makeSphere(0.5f, 24), composeTransform(Vec3(1), Vec3(0), Vec3(0, 0.5f, 0)), glossy);
    Material floor;
    floor.kd = Rgb(0.5f);
    addShape(s, "floor", makePlane(6), composeTransform(Vec3(1), Vec3(0), Vec3(0)), floor);
    return s;
}

class RealScene : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = new fs::path(fs::temp_directory_path() / ("envy-prt-real-" + std::to_string(::getpid())));
        fs::remove_all(*dir_);
        fs::create_directories(*dir_);
        transport_ = TransportCache::openOrBuild(sphereOnPlane(), dir_->string());
    }
    static void TearDownTestSuite() {
        transport_.reset();
        fs::remove_all(*dir_);
        delete dir_;
    }
    static fs::path* dir_;
    static std::shared_ptr<TransportCache> transport_;
};
fs::path* RealScene::dir_ = nullptr;
std::shared_ptr<TransportCache> RealScene::transport_;

TEST_F(RealScene, EveryTermReproducesTheExactRender) {
    const TransportSource& t = *transport_;
    CompressionSettings all;
    all.terms = int(t.texelCount());
    const CompressedTransport c = compress(t, all);
    for (const CubeMap& env :
         {test::skyMap(32), test::skyMap(8, Vec3(-0.5f, 0.2f, 0.8f), 5000.0f), CubeMap(8, Rgb(1.0f))}) {
        const ImageRgb exact = renderExact(t, env);
        EXPECT_LT(relativeL2Error(relight(c, env), exact), 1e-3);
        EXPECT_LT(relativeL2Error(renderDense(t, env), exact), 1e-5);
    }
}

TEST_F(RealScene, ErrorFallsWithTermsAndLayersRecompose) {
    const TransportSource& t = *transport_;
    const CubeMap sky = test::skyMap(8);
    const ImageRgb exact = renderExact(t, sky);
    double prev = INFINITY;
    for (int k : {8, 24, 96, 384}) {
        CompressionSettings s;
        s.terms = k;
        const double e = relativeL2Error(relight(compress(t, s), sky), exact);
        EXPECT_LT(e, prev) << "K=" << k;
        prev = e;
    }
    EXPECT_LT(prev, 1e-3);
    // Sun and sky as two layers: one pass, re-composed with weights, equals the weighted map.
    CompressionSettings s;
    s.terms = 60;
    const CompressedTransport c = compress(t, s);
    const CubeMap noSun = test::skyMap(8, Vec3(0.3f, 0.6f, 0.74f), 0.0f);
    const std::vector<CubeMap> layers = {sky - noSun, noSun};
    const LayeredImage li = relightLayers(c, layers);
    const std::vector<Rgb> w = {Rgb(0.5f, 0.7f, 2.0f), Rgb(1.5f)};
    const ImageRgb composed = li.compose(w);
    EXPECT_LT(relativeL2Error(composed, relight(c, layers[0] * w[0] + layers[1] * w[1])), 1e-5);
}

TEST_F(RealScene, CompressedCacheOfADiskTransport) {
    CompressionSettings s;
    s.terms = 50;
    const std::string dir = (*dir_ / "prt").string();
    bool built = false;
    const CompressedTransport a = openOrBuild(*transport_, s, dir, {}, &built);
    EXPECT_TRUE(built);
    EXPECT_EQ(a.sourceKey(), transport_->key());
    const CompressedTransport b = openOrBuild(*transport_, s, dir, {}, &built);
    EXPECT_FALSE(built);
    const CubeMap sky = test::skyMap(8);
    EXPECT_EQ(relight(a, sky).pixels, relight(b, sky).pixels);
}

}  // namespace
}  // namespace envy
