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
