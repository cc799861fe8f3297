// The disk cache: round trip, reuse, invalidation, corruption anywhere, atomicity.
#include "core/transport/transport_cache.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>
#include <vector>

#include "core/transport/render_exact.h"
#include "core/util/hash.h"
#include "transport_test_util.h"

namespace envy {
namespace {

namespace fs = std::filesystem;

Scene cacheScene() {
    return test::sphereScene(8, 4, 4, test::phong(Rgb(0.3f, 0.25f, 0.2f), Rgb(0.4f), 80), true);
}

std::vector<Rgb> rowOf(const TransportSource& t, uint32_t p) {
    std::vector<Rgb> r(t.texelCount());
    t.readRow(p, r);
    return r;
}

/// Files in \p dir other than the entries' (empty) lock files.
size_t filesIn(const std::string& dir) {
    size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() != ".lock";
    return n;
}

void flipByte(const std::string& path, uint64_t offset) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(std::streamoff(offset));
    char c = 0;
    f.read(&c, 1);
    c = char(c ^ 0x5A);
    f.seekp(std::streamoff(offset));
    f.write(&c, 1);
}

/// Half precision: 2⁻¹¹ relative, and the subnormal range's absolute bound (tiny).
void expectRowsMatch(const std::vector<Rgb>& stored, std::span<const Rgb> exact, uint32_t p) {
    ASSERT_EQ(stored.size(), exact.size());
    for (size_t j = 0; j < exact.size(); ++j)
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(stored[j][c], exact[j][c], exact[j][c] * (1.01f / 2048.0f) + 1e-8f)
                << "pixel " << p << " texel " << j;
}

class TransportCacheTest : public ::testing::Test {
protected:
    test::TempDir dir;
    Scene scene = cacheScene();

    std::shared_ptr<TransportCache> build(bool* built = nullptr, std::string* warning = nullptr) {
        return TransportCache::openOrBuild(scene, dir.str(), {}, built, warning);
    }
};

// Issue 12: two precomputes of one scene both computed it. The second now waits for the
// first's lock and reuses its file.
TEST_F(TransportCacheTest, TwoBuildsOfOneSceneComputeItOnce) {
    bool built[2] = {false, false};
    std::shared_ptr<TransportCache> caches[2];
    std::thread other([&] { caches[1] = build(&built[1]); });
    caches[0] = build(&built[0]);
    other.join();
    EXPECT_EQ(int(built[0]) + int(built[1]), 1) << "exactly one of them computed the transport";
    EXPECT_EQ(caches[0]->path(), caches[1]->path());
    EXPECT_EQ(rowOf(*caches[0], 5), rowOf(*caches[1], 5));
    EXPECT_EQ(filesIn(dir.str()), 1u);
}

TEST_F(TransportCacheTest, RoundTripMatchesThePrecompute) {
    bool built = false;
    std::string warning = "x";
    const auto cache = build(&built, &warning);
    EXPECT_TRUE(built);
    EXPECT_EQ(warning, "");
    EXPECT_EQ(cache->path(),
              (dir.path() / TransportCache::fileNameFor(TransportCache::keyFor(scene))).string());
    EXPECT_EQ(filesIn(dir.str()), 1u);
    const auto mem = precomputeInMemory(scene);
    ASSERT_EQ(cache->width(), 8);
    ASSERT_EQ(cache->height(), 8);
    ASSERT_EQ(cache->lightFaceRes(), 4);
    EXPECT_EQ(cache->key(), TransportCache::keyFor(scene));
    EXPECT_NE(cache->key(), mem->key());  // half-precision copy: not the same matrix
    for (uint32_t p = 0; p < cache->pixelCount(); ++p) {
        expectRowsMatch(rowOf(*cache, p), mem->row(p), p);
        const PixelSample &a = cache->pixel(p), &b = mem->pixel(p);
        EXPECT_EQ(a.hit, b.hit);
        EXPECT_EQ(a.position, b.position);
        EXPECT_EQ(a.normal, b.normal);
        EXPECT_EQ(a.viewDir, b.viewDir);
        EXPECT_EQ(a.material, b.material);
        EXPECT_EQ(a.coverage, b.coverage);
    }
    // forEachBlock streams the same rows, in order, covering every pixel once.
    uint32_t next = 0;
    cache->forEachBlock([&](uint32_t first, uint32_t count, std::span<const Rgb> rows) {
        EXPECT_EQ(first, next);
        for (uint32_t q = 0; q < count; ++q) {
            const auto r = rowOf(*cache, first + q);
            EXPECT_TRUE(std::equal(r.begin(), r.end(), rows.begin() + ptrdiff_t(q * cache->texelCount())));
        }
        next = first + count;
    });
    EXPECT_EQ(next, cache->pixelCount());
    const ImageRgb a = renderExact(*cache, test::syntheticSky(4)),
                   b = renderExact(*mem, test::syntheticSky(4));
    for (size_t p = 0; p < a.pixels.size(); ++p)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(a.pixels[p][c], b.pixels[p][c], 1e-3f * b.pixels[p][c] + 1e-6f);
}

TEST_F(TransportCacheTest, ReopeningReusesTheFile) {
    const auto first = build();
    const auto firstRow = rowOf(*first, 20);
    bool built = true;
    std::string warning = "x";
    int progressCalls = 0;
    const auto again = TransportCache::openOrBuild(
        scene, dir.str(), [&](double) { return ++progressCalls, true; }, &built, &warning);
    EXPECT_FALSE(built);
    EXPECT_EQ(warning, "");
    EXPECT_EQ(progressCalls, 0);  // nothing was computed
    EXPECT_EQ(rowOf(*again, 20), firstRow);
    EXPECT_EQ(filesIn(dir.str()), 1u);
}

TEST_F(TransportCacheTest, ChangedSceneOrSettingsRebuild) {
    build();
    const uint64_t before = TransportCache::keyFor(scene);
    scene.materials[0].kd = Rgb(0.31f, 0.25f, 0.2f);
    EXPECT_NE(TransportCache::keyFor(scene), before);
    bool built = false;
    build(&built);
    EXPECT_TRUE(built);
    EXPECT_EQ(filesIn(dir.str()), 2u);
    for (auto change :
         {+[](Scene& s) { s.transport.samplesPerPixel = 1; }, +[](Scene& s) { s.transport.lightFaceRes = 2; },
          +[](Scene& s) { s.camera.fovYDeg += 1; }}) {
        Scene other = scene;
        change(other);
        EXPECT_NE(TransportCache::keyFor(other), TransportCache::keyFor(scene));
    }
}

struct Region {
    const char* name;
    uint64_t (*offset)(const TransportCacheInfo&);
};

class CorruptCache : public TransportCacheTest, public ::testing::WithParamInterface<Region> {};

// One flipped byte anywhere in the file is caught on open and the file is recomputed.
TEST_P(CorruptCache, FlippedByteIsDetectedAndRebuilt) {
    const auto good = build();
    const std::string path = good->path();
    const auto goodRow = rowOf(*good, 9);
    const TransportCacheInfo info = probeCache(path, true);
    ASSERT_TRUE(info.valid) << info.problem;
    flipByte(path, GetParam().offset(info));
    const TransportCacheInfo bad = probeCache(path, true);
    EXPECT_FALSE(bad.valid);
    EXPECT_NE(bad.problem, "");
    bool built = false;
    std::string warning;
    const auto rebuilt = build(&built, &warning);
    EXPECT_TRUE(built);
    EXPECT_NE(warning.find("is unusable"), std::string::npos) << warning;
    EXPECT_NE(warning.find(path), std::string::npos) << warning;
    EXPECT_EQ(rowOf(*rebuilt, 9), goodRow);
    EXPECT_TRUE(probeCache(path, true).valid);
    EXPECT_EQ(filesIn(dir.str()), 1u);
}

INSTANTIATE_TEST_SUITE_P(
    Regions, CorruptCache,
    ::testing::Values(
        Region{"magic", [](const TransportCacheInfo&) -> uint64_t { return 2; }},
        Region{"dimensions", [](const TransportCacheInfo&) -> uint64_t { return 40; }},
        Region{"reserved", [](const TransportCacheInfo&) -> uint64_t { return 200; }},
        Region{"checksums", [](const TransportCacheInfo& i) { return i.checksumsOffset + 13; }},
        Region{"pixels", [](const TransportCacheInfo& i) { return i.pixelsOffset + 48 * 5 + 20; }},
        Region{"firstRow", [](const TransportCacheInfo& i) { return i.rowsOffset + 3; }},
        Region{"middleRow", [](const TransportCacheInfo& i) { return i.rowsOffset + 7 * i.rowBytes + 101; }},
        Region{"lastByte", [](const TransportCacheInfo& i) { return i.fileBytes - 1; }}),
    [](const ::testing::TestParamInfo<Region>& p) { return std::string(p.param.name); });

TEST_F(TransportCacheTest, TruncatedOrExtendedFileIsRebuilt) {
    const std::string path = build()->path();
    const uint64_t size = fs::file_size(path);
    fs::resize_file(path, size - 100);
    EXPECT_NE(probeCache(path).problem.find("truncated"), std::string::npos);
    bool built = false;
    std::string warning;
    build(&built, &warning);
    EXPECT_TRUE(built);
    EXPECT_NE(warning.find("truncated"), std::string::npos) << warning;
    EXPECT_EQ(fs::file_size(path), size);
    fs::resize_file(path, size + 1);
    EXPECT_NE(probeCache(path).problem.find("longer than its header says"), std::string::npos);
}

TEST_F(TransportCacheTest, OtherFormatVersionIsStale) {
    const std::string path = build()->path();
    // Rewrite the version field (offset 8) and re-seal the header (docs/transport-cache.md),
    // as a future release would have written it.
    std::vector<uint8_t> header(256);
    {
        std::ifstream f(path, std::ios::binary);
        f.read(reinterpret_cast<char*>(header.data()), 256);
    }
    const uint32_t version = 999;
    std::memcpy(&header[8], &version, 4);
    const uint64_t h = hashBytes(header.data(), 248);
    std::memcpy(&header[248], &h, 8);
    {
        std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
        f.write(reinterpret_cast<const char*>(header.data()), 256);
    }
    const TransportCacheInfo info = probeCache(path);
    EXPECT_TRUE(info.stale);
    EXPECT_EQ(info.formatVersion, 999u);
    bool built = false;
    std::string warning;
    build(&built, &warning);
    EXPECT_TRUE(built);
    EXPECT_NE(warning.find("cache format version 999"), std::string::npos) << warning;
}

TEST_F(TransportCacheTest, FileOfAnotherSceneUnderThisNameIsStale) {
    const std::string pathA = build()->path();
    Scene other = scene;
    other.materials[0].exponent = 20;
    const std::string pathB =
        (dir.path() / TransportCache::fileNameFor(TransportCache::keyFor(other))).string();
    fs::copy_file(pathA, pathB);
    bool built = false;
    std::string warning;
    TransportCache::openOrBuild(other, dir.str(), {}, &built, &warning);
    EXPECT_TRUE(built);
    EXPECT_NE(warning.find("holds the transport of another scene or settings"), std::string::npos) << warning;
    EXPECT_EQ(probeCache(pathB).key, TransportCache::keyFor(other));
}

TEST_F(TransportCacheTest, CancellationLeavesNoFile) {
    int calls = 0;
    EXPECT_THROW(TransportCache::openOrBuild(scene, dir.str(), [&](double) { return ++calls < 2; }),
                 Cancelled);
    EXPECT_EQ(filesIn(dir.str()), 0u);
}

TEST_F(TransportCacheTest, LazyOpenCatchesCorruptionOnRead) {
    const std::string path = build()->path();
    const TransportCacheInfo info = probeCache(path);
    flipByte(path, info.rowsOffset + 5 * info.rowBytes + 8);
    EXPECT_THROW(TransportCache::open(path, TransportCache::keyFor(scene), true), Error);
    const auto lazy = TransportCache::open(path, TransportCache::keyFor(scene), false);
    EXPECT_NO_THROW(rowOf(*lazy, 4));
    try {
        rowOf(*lazy, 5);
        FAIL() << "corrupt row served";
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), path);
        EXPECT_NE(std::string(e.what()).find("row 5 does not match its checksum"), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(lazy->forEachBlock([](uint32_t, uint32_t, std::span<const Rgb>) {}), Error);
}

TEST_F(TransportCacheTest, RecentRowsComeFromMemory) {
    const auto cache = build();
    const auto row = rowOf(*cache, 11);
    // Once read (and verified), a row is served from memory even if the disk goes bad.
    flipByte(cache->path(), cache->info().rowsOffset + 11 * cache->info().rowBytes);
    EXPECT_EQ(rowOf(*cache, 11), row);
    cache->setRowCacheBytes(0);  // keeps one row: the most recent
    EXPECT_NO_THROW(rowOf(*cache, 12));
    EXPECT_THROW(rowOf(*cache, 11), Error);
}

TEST_F(TransportCacheTest, ProbeReportsTheHeader) {
    const auto cache = build();
    const TransportCacheInfo info = probeCache(cache->path(), true);
    EXPECT_TRUE(info.valid);
    EXPECT_TRUE(info.readable);
    EXPECT_EQ(info.problem, "");
    EXPECT_EQ(info.formatVersion, TransportCache::kFormatVersion);
    EXPECT_EQ(info.key, TransportCache::keyFor(scene));
    EXPECT_EQ(info.sceneHash, scene.contentHash());
    EXPECT_EQ(info.width, 8);
    EXPECT_EQ(info.height, 8);
    EXPECT_EQ(info.lightFaceRes, 4);
    EXPECT_EQ(info.samplesPerPixel, 4);
    EXPECT_EQ(info.rowBytes, 96u * 3 * 2);
    EXPECT_EQ(info.fileBytes, 256 + 64 * (8 + 48 + info.rowBytes));
    EXPECT_GT(info.occlusionRays, 0u);
    EXPECT_GT(info.precomputeSeconds, 0.0);
    EXPECT_GT(info.createdUnixSeconds, 1600000000);

    const std::string other = (dir.path() / "not-a-cache.envt").string();
    std::ofstream(other) << std::string(300, 'x');
    EXPECT_NE(probeCache(other).problem.find("not an envyLight transport cache"), std::string::npos);
    EXPECT_FALSE(probeCache(other).readable);
    EXPECT_NE(probeCache((dir.path() / "missing").string()).problem.find("cannot open"), std::string::npos);
}

TEST_F(TransportCacheTest, AbandonedTemporaryFilesAreRemoved) {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);  // a process id that no longer runs
    const std::string name = TransportCache::fileNameFor(TransportCache::keyFor(scene));
    const auto stale = dir.path() / ("." + name + ".tmp-" + std::to_string(child) + "-0");
    const auto live = dir.path() / ("." + name + ".tmp-" + std::to_string(::getpid()) + "-99");
    std::ofstream(stale) << "partial";
    std::ofstream(live) << "another thread's build";
    build();
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_TRUE(fs::exists(live));
}

TEST(TransportCacheDir, DefaultFollowsTheEnvironment) {
    auto saved = [](const char* n) {
        const char* v = std::getenv(n);
        return v ? std::optional<std::string>(v) : std::nullopt;
    };
    const auto envy = saved("ENVY_CACHE_DIR"), xdg = saved("XDG_CACHE_HOME"), home = saved("HOME");
    ::setenv("ENVY_CACHE_DIR", "/a/envy", 1);
    ::setenv("XDG_CACHE_HOME", "/b/xdg", 1);
    ::setenv("HOME", "/c/home", 1);
    EXPECT_EQ(TransportCache::defaultCacheDir(), "/a/envy");
    ::unsetenv("ENVY_CACHE_DIR");
    EXPECT_EQ(TransportCache::defaultCacheDir(), "/b/xdg/envylight");
    ::setenv("XDG_CACHE_HOME", "", 1);
    EXPECT_EQ(TransportCache::defaultCacheDir(), "/c/home/.cache/envylight");
    auto restore = [](const char* n, const std::optional<std::string>& v) {
        if (v)
            ::setenv(n, v->c_str(), 1);
        else
            ::unsetenv(n);
    };
    restore("ENVY_CACHE_DIR", envy);
    restore("XDG_CACHE_HOME", xdg);
    restore("HOME", home);
}

TEST(TransportCacheDir, UnwritableDirectoryIsAnError) {
    try {
        TransportCache::openOrBuild(cacheScene(), "/proc/envylight-cache", {});
        FAIL() << "no error";
    } catch (const Cancelled&) {
        FAIL() << "cancelled";
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), "/proc/envylight-cache");
        EXPECT_NE(std::string(e.what()).find("cannot create the transport cache directory"),
                  std::string::npos);
    }
}

}  // namespace
}  // namespace envy
