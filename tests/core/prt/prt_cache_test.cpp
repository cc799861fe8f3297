// Tests of core/prt/prt_cache.cpp: round trip, reuse, corruption and staleness detection
// with rebuild, atomic writes, and an unwritable cache directory.
#include "core/prt/prt_cache.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/prt/relight.h"
#include "prt_test_util.h"

namespace envy {
namespace {

namespace fs = std::filesystem;

class PrtCache : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("envy-prt-cache-" + std::to_string(::getpid()) + "-" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        source_ = test::lobeTransport(5, 4, 8, 17, /*key*/ 0xABCDEF);
        settings_.terms = 40;
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::vector<uint8_t> bytesOf(const std::string& path) {
        std::ifstream f(path, std::ios::binary);
        return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
    }
    void writeBytes(const std::string& path, const std::vector<uint8_t>& b) {
        std::ofstream f(path, std::ios::binary | std::ios::trunc);
        f.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
    }
    static void expectSame(const CompressedTransport& a, const CompressedTransport& b) {
        ASSERT_EQ(a.termCount(), b.termCount());
        ASSERT_EQ(a.listCount(), b.listCount());
        EXPECT_TRUE(std::equal(a.view().terms.begin(), a.view().terms.end(), b.view().terms.begin()));
        EXPECT_TRUE(std::equal(a.view().offsets.begin(), a.view().offsets.end(), b.view().offsets.begin()));
        EXPECT_TRUE(std::equal(a.view().scales.begin(), a.view().scales.end(), b.view().scales.begin()));
        EXPECT_TRUE(std::equal(a.view().scaling.begin(), a.view().scaling.end(), b.view().scaling.begin()));
        EXPECT_EQ(a.width(), b.width());
        EXPECT_EQ(a.height(), b.height());
        EXPECT_EQ(a.lightFaceRes(), b.lightFaceRes());
        EXPECT_EQ(a.sourceKey(), b.sourceKey());
        EXPECT_EQ(a.settings(), b.settings());
    }

    fs::path dir_;
    std::unique_ptr<InMemoryTransport> source_;
    CompressionSettings settings_;
};

TEST_F(PrtCache, RoundTripAndReuse) {
    bool built = false;
    std::string warning = "x";
    const CompressedTransport first = openOrBuild(*source_, settings_, dir_.string(), {}, &built, &warning);
    EXPECT_TRUE(built);
    EXPECT_EQ(warning, "");
    const std::string path = prtCachePath(dir_.string(), 0xABCDEF, settings_);
    ASSERT_TRUE(fs::exists(path));
    EXPECT_EQ(fs::file_size(path) % 4096, 0u);
    // No temporary files are left behind.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);

    const CompressedTransport again = openOrBuild(*source_, settings_, dir_.string(), {}, &built, &warning);
    EXPECT_FALSE(built);
    EXPECT_EQ(warning, "");
    expectSame(first, again);
    const CubeMap sky = test::skyMap(8);
    const ImageRgb a = relight(first, sky), b = relight(again, sky);
    EXPECT_EQ(a.pixels, b.pixels);

    // Every other setting round-trips too, each under its own name.
    for (int v = 0; v < 4; ++v) {
        CompressionSettings other = settings_;
        if (v == 0) other.rgb = RgbMode::PerChannel;
        if (v == 1) other.rgb = RgbMode::Luminance;
        if (v == 2) other.budget = TermBudget::PerPixel;
        if (v == 3) other.selection = TermSelection::AreaWeighted;
        const CompressedTransport c1 = openOrBuild(*source_, other, dir_.string(), {}, &built, &warning);
        EXPECT_TRUE(built) << other.describe();
        const CompressedTransport c2 = openOrBuild(*source_, other, dir_.string(), {}, &built, &warning);
        EXPECT_FALSE(built) << other.describe();
        EXPECT_EQ(warning, "") << other.describe();
        expectSame(c1, c2);
        EXPECT_NE(prtCachePath(dir_.string(), 0xABCDEF, other), path);
    }
}

TEST_F(PrtCache, AFlippedByteAnywhereIsDetectedAndRebuilt) {
    openOrBuild(*source_, settings_, dir_.string());
    const std::string path = prtCachePath(dir_.string(), 0xABCDEF, settings_);
    const std::vector<uint8_t> good = bytesOf(path);
    // Header field, header padding, each section, section padding, the last byte.
    const CompressedTransport ref = readPrtCache(path, 0xABCDEF, settings_);
    const size_t termsAt =
        size_t(ref.view().terms.data() - reinterpret_cast<const std::byte*>(ref.view().offsets.data())) +
        4096;
    for (size_t at :
         {size_t(30), size_t(1000), size_t(4096 + 3), termsAt + 13, termsAt - 1, good.size() - 1}) {
        std::vector<uint8_t> bad = good;
        bad[at] ^= 0x10;
        writeBytes(path, bad);
        bool built = false;
        std::string warning;
        const CompressedTransport t = openOrBuild(*source_, settings_, dir_.string(), {}, &built, &warning);
        EXPECT_TRUE(built) << "byte " << at;
        EXPECT_NE(warning.find(path + ": corrupt cache file"), std::string::npos) << warning;
        EXPECT_NE(warning.find("; rebuilt"), std::string::npos) << warning;
        expectSame(t, ref);
        // The rebuilt file is good again.
        EXPECT_EQ(bytesOf(path), good) << "byte " << at;
    }
}

TEST_F(PrtCache, StaleAndForeignFilesAreRebuiltWithAWarning) {
    openOrBuild(*source_, settings_, dir_.string());
    const std::string path = prtCachePath(dir_.string(), 0xABCDEF, settings_);
    const std::vector<uint8_t> good = bytesOf(path);

    // Another scene's file under this scene's name (a key collision, a copied cache…).
    auto other = test::lobeTransport(5, 4, 8, 18, /*key*/ 0x123);
    const std::string otherPath = prtCachePath(dir_.string(), 0x123, settings_);
    fs::copy_file(path, otherPath);
    bool built = false;
    std::string warning;
    openOrBuild(*other, settings_, dir_.string(), {}, &built, &warning);
    EXPECT_TRUE(built);
    EXPECT_EQ(
        warning,
        otherPath +
            ": stale cache: made for transport key 0000000000abcdef, expected 0000000000000123; rebuilt");
    EXPECT_NO_THROW(readPrtCache(otherPath, 0x123, settings_));

    // Other settings under these settings' name.
    CompressionSettings more = settings_;
    more.terms = 41;
    fs::copy_file(path, prtCachePath(dir_.string(), 0xABCDEF, more));
    openOrBuild(*source_, more, dir_.string(), {}, &built, &warning);
    EXPECT_TRUE(built);
    EXPECT_NE(
        warning.find(
            "stale cache: made with settings {terms=40 selection=magnitude rgb=max-channel budget=image}, "
            "expected {terms=41 selection=magnitude rgb=max-channel budget=image}"),
        std::string::npos)
        << warning;

    // Another format version, a truncated file, not a cache at all.
    std::vector<uint8_t> v2 = good;
    v2[8] = 2;
    writeBytes(path, v2);
    openOrBuild(*source_, settings_, dir_.string(), {}, &built, &warning);
    EXPECT_TRUE(built);
    EXPECT_EQ(warning, path + ": cache format version 2, this program reads version 1; rebuilt");
    writeBytes(path, std::vector<uint8_t>(good.begin(), good.end() - 4096));
    openOrBuild(*source_, settings_, dir_.string(), {}, &built, &warning);
    EXPECT_TRUE(built);
    EXPECT_NE(warning.find("truncated cache file"), std::string::npos) << warning;
    writeBytes(path, std::vector<uint8_t>(5000, 'x'));
    openOrBuild(*source_, settings_, dir_.string(), {}, &built, &warning);
    EXPECT_EQ(warning, path + ": not an envyLight PRT cache file; rebuilt");
    EXPECT_EQ(bytesOf(path), good);
}

TEST_F(PrtCache, ReadErrorsSayWhere) {
    try {
        readPrtCache((dir_ / "missing.envyprt").string(), 1, settings_);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), (dir_ / "missing.envyprt").string());
        EXPECT_NE(std::string(e.what()).find("cannot open cache file"), std::string::npos);
    }
}

TEST_F(PrtCache, CancelledBuildWritesNothing) {
    auto big = test::lobeTransport(32, 32, 4, 1, 99);  // 4 blocks: progress is called 4 times
    EXPECT_THROW(openOrBuild(*big, settings_, dir_.string(), [](double) { return false; }), Cancelled);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 0);
}

TEST_F(PrtCache, AFileThatCannotBeWrittenStillReturnsTheTransport) {
    // A directory squatting on the cache file's name: unreadable as a cache, and the
    // final rename onto it fails (this works for root too, unlike permission bits).
    const std::string path = prtCachePath(dir_.string(), 0xABCDEF, settings_);
    fs::create_directories(fs::path(path) / "x");
    bool built = false;
    std::string warning;
    const CompressedTransport t = openOrBuild(*source_, settings_, dir_.string(), {}, &built, &warning);
    EXPECT_TRUE(built);
    EXPECT_FALSE(t.empty());
    EXPECT_NE(warning.find("; rebuilt, but " + path + ": cannot write"), std::string::npos) << warning;
    EXPECT_EQ(relight(t, test::skyMap(8)).pixels,
              relight(compress(*source_, settings_), test::skyMap(8)).pixels);
}

}  // namespace
}  // namespace envy
