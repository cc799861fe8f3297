// The precompute's visiting order (docs/transport-cache.md, "Visiting order"): coarse to fine
// visits every pixel once, the 8-grid first; and the transport it computes — in memory and
// as a cache file — is the same, byte for byte, as the one computed in raster order, whatever
// the block size or the number of threads.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "core/transport/precompute.h"
#include "core/transport/transport_cache.h"
#include "transport_test_util.h"

namespace envy {
namespace {

TEST(PixelVisitOrder, CoarseToFineVisitsEveryPixelOnceCoarsestGridFirst) {
    for (auto [w, h] : {std::pair{16, 16}, std::pair{13, 10}, std::pair{1, 1}, std::pair{9, 3}}) {
        const auto order = pixelVisitOrder(w, h, PixelOrder::CoarseToFine);
        ASSERT_EQ(order.size(), size_t(w * h));
        EXPECT_EQ(std::set<uint32_t>(order.begin(), order.end()).size(), order.size()) << w << "×" << h;
        // Levels come in order 8, 4, 2, 1, each in raster order; the 8-grid is (x, y) with
        // both multiples of 8: ⌈w/8⌉·⌈h/8⌉ pixels.
        const size_t coarse = size_t((w + 7) / 8) * size_t((h + 7) / 8);
        int lastStep = kCoarsestStep;
        for (size_t i = 0; i < order.size(); ++i) {
            const int x = int(order[i] % uint32_t(w)), y = int(order[i] / uint32_t(w));
            const int step = coarseLevelStep(x, y);
            EXPECT_EQ(step == 8, i < coarse) << "pixel " << x << "," << y;
            EXPECT_LE(step, lastStep);
            if (i > 0 && step == lastStep) EXPECT_GT(order[i], order[i - 1]);
            lastStep = step;
        }
    }
    const auto raster = pixelVisitOrder(5, 4, PixelOrder::Raster);
    for (uint32_t p = 0; p < raster.size(); ++p) EXPECT_EQ(raster[p], p);
    EXPECT_EQ(coarseLevelStep(16, 8), 8);
    EXPECT_EQ(coarseLevelStep(4, 12), 4);
    EXPECT_EQ(coarseLevelStep(6, 2), 2);
    EXPECT_EQ(coarseLevelStep(6, 3), 1);
}

/// A scene with shadows, glossy highlights and jittered sub-samples (4 spp), at a size that
/// is not a multiple of 8.
Scene orderScene() {
    Scene s = test::sphereScene(20, 4, 4, test::phong(Rgb(0.4f), Rgb(0.3f), 30), /*ground=*/true);
    s.camera.width = 21;
    s.camera.height = 18;
    return s;
}

TEST(PrecomputeOrder, CoarseToFineGivesTheRasterTransportBitForBitOnAnyThreadsAndBlocks) {
    const Scene scene = orderScene();
    PrecomputeOptions raster;
    raster.order = PixelOrder::Raster;
    std::unique_ptr<InMemoryTransport> ref;
    tbb::task_arena one(1);
    one.execute([&] { ref = precomputeInMemory(scene, {}, nullptr, raster); });
    for (uint32_t block : {1u, 7u, 16u, 64u}) {
        PrecomputeOptions c2f;
        c2f.blockPixels = block;
        const auto t = precomputeInMemory(scene, {}, nullptr, c2f);  // every thread of the machine
        ASSERT_EQ(t->pixelCount(), ref->pixelCount());
        for (uint32_t p = 0; p < t->pixelCount(); ++p) {
            ASSERT_EQ(std::memcmp(t->row(p).data(), ref->row(p).data(), t->texelCount() * sizeof(Rgb)), 0)
                << "row of pixel " << p << ", block " << block;
            const PixelSample &a = t->pixel(p), &b = ref->pixel(p);
            ASSERT_EQ(a.hit, b.hit);
            ASSERT_EQ(std::memcmp(&a.position, &b.position, sizeof a.position), 0);
            ASSERT_EQ(std::memcmp(&a.normal, &b.normal, sizeof a.normal), 0);
            ASSERT_EQ(a.material, b.material);
            ASSERT_EQ(a.coverage, b.coverage);
        }
    }
}

std::string fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(PrecomputeOrder, TheCacheFileIsByteIdenticalToOneBuiltInRasterOrder) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("envy-order-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const Scene scene = orderScene();
    PrecomputeOptions raster;
    raster.order = PixelOrder::Raster;
    const auto a = TransportCache::build(scene, (dir / "raster.envt").string(), {}, nullptr, raster);
    const auto b = TransportCache::build(scene, (dir / "c2f.envt").string());  // the default order
    const TransportCacheInfo &ia = a->info(), &ib = b->info();
    EXPECT_EQ(ia.key, ib.key);
    EXPECT_EQ(ia.fileBytes, ib.fileBytes);
    // Everything after the header — checksum table, pixel samples, rows — is the same; the
    // header differs only in when the file was made and how long it took.
    const uint64_t body = std::min({ia.checksumsOffset, ia.pixelsOffset, ia.rowsOffset});
    ASSERT_GT(body, 0u);
    const std::string fa = fileBytes(a->path()), fb = fileBytes(b->path());
    ASSERT_EQ(fa.size(), ia.fileBytes);
    ASSERT_EQ(fb.size(), ib.fileBytes);
    EXPECT_TRUE(fa.compare(body, std::string::npos, fb, body, std::string::npos) == 0);
    EXPECT_TRUE(probeCache(b->path(), /*verifyRows=*/true).valid);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace envy

#include "core/transport/progressive_render.h"
#include "core/transport/render_exact.h"

namespace envy {
namespace {

TEST(ProgressiveRender, ShowsTheCoarseGridUpsampledThenTheExactRender) {
    // The precompute's observer feeds it; stopped after the 8-grid (cancelled), every pixel
    // shows its 8-grid anchor's exact value; complete, it is the exact render T·L.
    const Scene scene = orderScene();
    const int n = scene.transport.lightFaceRes;
    const CubeMap light = lightForTransport(test::syntheticSky(8), n);
    const auto exact = precomputeInMemory(scene);
    const ImageRgb reference = renderExact(*exact, light);
    const int w = scene.camera.width, h = scene.camera.height;
    const size_t coarse = size_t((w + 7) / 8) * size_t((h + 7) / 8);

    ProgressiveRender partial(w, h, light);
    PrecomputeOptions opts;
    opts.blockPixels = 1;
    opts.observer = [&](std::span<const uint32_t> px, std::span<const Rgb> rows) { partial.add(px, rows); };
    size_t done = 0;
    tbb::task_arena one(1);  // one thread: the work stops exactly where asked
    one.execute([&] {
        EXPECT_THROW(precomputeInMemory(scene, [&](double f) { return (done = size_t(f * w * h + 0.5)) <= coarse; },
                                        nullptr, opts),
                     Cancelled);
    });
    EXPECT_GE(partial.fraction(), double(coarse) / (w * h) - 1e-9);
    EXPECT_LT(partial.fraction(), 0.5);
    const ImageRgb early = partial.image();
    auto near = [](Rgb a, Rgb b) {
        for (int c = 0; c < 3; ++c)
            if (std::abs(a[c] - b[c]) > 1e-5f * std::max(1.0f, std::abs(b[c]))) return false;
        return true;
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t p = size_t(y) * size_t(w) + size_t(x);
            // Done pixels show themselves (the 8-grid among them); the rest the anchor of a
            // grid level that is done, the 8-grid's at worst.
            bool matches = false;
            for (int step : {1, 2, 4, 8}) {
                const size_t anchor = size_t(y - y % step) * size_t(w) + size_t(x - x % step);
                matches = matches || near(early.pixels[p], reference.pixels[anchor]);
            }
            ASSERT_TRUE(matches) << x << "," << y;
            if (x % 8 == 0 && y % 8 == 0) ASSERT_TRUE(near(early.pixels[p], reference.pixels[p])) << x << "," << y;
        }

    ProgressiveRender full(w, h, light);
    opts.observer = [&](std::span<const uint32_t> px, std::span<const Rgb> rows) { full.add(px, rows); };
    precomputeInMemory(scene, {}, nullptr, opts);
    EXPECT_DOUBLE_EQ(full.fraction(), 1.0);
    const ImageRgb all = full.image();
    for (size_t p = 0; p < all.pixels.size(); ++p) ASSERT_TRUE(near(all.pixels[p], reference.pixels[p])) << p;
}

}  // namespace
}  // namespace envy
