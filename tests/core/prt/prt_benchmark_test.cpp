// Tests of core/prt/prt_benchmark.cpp at tiny sizes: the JSON pieces `envylight bench`
// assembles have the documented keys and values consistent with independent computations
// (timings themselves are benchmarks, not tests).
#include "core/prt/prt_benchmark.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/prt/dense_render.h"
#include "prt_test_util.h"

namespace envy {
namespace {

namespace fs = std::filesystem;

std::vector<bench::NamedMap> twoMaps(int n) {
    return {{"sky", test::skyMap(n)}, {"low-sun", test::skyMap(n, Vec3(-0.6f, 0.1f, 0.8f), 2000.0f)}};
}

TEST(Bench, Median) {
    EXPECT_EQ(bench::median({3, 1, 2}), 2);
    EXPECT_EQ(bench::median({4, 1, 3, 2}), 2.5);
    EXPECT_EQ(bench::median({}), 0);
}

TEST(Bench, BandwidthProbeMeasuresSomething) {
    const bench::Bandwidth b = bench::measureBandwidth(size_t(4) << 20, 2);
    EXPECT_GT(b.triadGBs, 0.1);
    EXPECT_GT(b.readGBs, 0.1);
    EXPECT_GE(b.threads, 1);
    const nlohmann::json j = bench::toJson(b);
    EXPECT_EQ(j["array_mb"], 4.0);
    EXPECT_EQ(j["triad_gbs"], b.triadGBs);
}

TEST(Bench, RunBenchReportsTheDocumentedKeys) {
    const int n = 8;
    auto t = test::lobeTransport(8, 6, n, 5, 4242);
    const auto maps = twoMaps(n);
    const fs::path dir = fs::temp_directory_path() / ("envy-prt-bench-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    bench::BenchSettings s;
    s.compression.terms = 40;
    s.cacheDir = dir.string();
    s.runs = 2;
    s.denseRuns = 1;
    s.errorTerms = {12, 40, 6 * n * n};
    s.bandwidthArrayBytes = size_t(4) << 20;
    const nlohmann::json j = bench::runBench(*t, maps, s);
    for (const char* key :
         {"relight_ms", "relight_multiply_ms", "relight_prepare_ms", "relight_layers2_ms", "relight_cpu_ms",
          "relight_multiply_cpu_ms", "relight_bound_cpu_ms", "relight_dense_ms", "relight_dense_multiply_ms",
          "relight_bound_ms", "relight_bound_read_ms"})
        EXPECT_GT(j.at(key).get<double>(), 0) << key;
    EXPECT_EQ(j["cache"]["built"], true);
    EXPECT_EQ(j["cache"]["warning"], "");
    EXPECT_TRUE(fs::exists(j["cache"]["path"].get<std::string>()));

    // Size and bound from the transport itself.
    const CompressedTransport c = compress(*t, s.compression);
    const double mb = double(c.bytesPerRelight()) / (1024.0 * 1024.0);
    EXPECT_DOUBLE_EQ(j["cache_mb"].get<double>(), mb);
    EXPECT_NEAR(j["relight_bound_ms"].get<double>(),
                double(c.bytesPerRelight()) / (j["bandwidth"]["triad_gbs"].get<double>() * 1e6), 1e-12);
    EXPECT_EQ(j["transport"]["stored_terms"], c.termCount());
    EXPECT_EQ(j["kernel"], toString(resolveKernel(Kernel::Auto)));

    // Errors: worst over the maps, recomputed independently; all terms ⇒ f16 rounding only.
    const nlohmann::json& e = j["prt_rel_error"];
    ASSERT_EQ(e.size(), 3u);
    for (int k : s.errorTerms) {
        const std::string key = std::to_string(k);
        CompressionSettings ck = s.compression;
        ck.terms = k;
        const CompressedTransport ct = compress(*t, ck);
        double worst = 0;
        for (const auto& m : maps) {
            const double err = test::relError(relight(ct, m.map), test::bruteForce(*t, m.map));
            EXPECT_NEAR(j["prt_rel_error_by_map"][m.name][key].get<double>(), err, 1e-6 + 1e-4 * err)
                << m.name << " " << k;
            worst = std::max(worst, err);
        }
        EXPECT_NEAR(e[key].get<double>(), worst, 1e-6 + 1e-4 * worst) << key;
    }
    EXPECT_GT(e["12"].get<double>(), e["40"].get<double>());
    EXPECT_LT(e[std::to_string(6 * n * n)].get<double>(), 1e-3);

    // The second run reuses the cache file.
    s.denseRuns = 0;
    s.errorTerms.clear();
    const nlohmann::json again = bench::runBench(*t, maps, s);
    EXPECT_EQ(again["cache"]["built"], false);
    EXPECT_FALSE(again.contains("relight_dense_ms"));
    fs::remove_all(dir);

    try {
        bench::runBench(*t, {}, s);
        FAIL();
    } catch (const Error& err) {
        EXPECT_STREQ(err.what(), "bench: no environment maps to relight");
    }
}

TEST(Bench, RgbAndLightTermStudies) {
    const int n = 8;
    auto t = test::lobeTransport(6, 6, n, 6);
    const auto maps = twoMaps(n);
    const std::vector<int> terms = {20, 6 * n * n};
    const nlohmann::json rgb = bench::benchRgbModes(*t, maps, terms, 1);
    ASSERT_EQ(rgb["rgb_modes"].size(), 6u);
    for (const auto& row : rgb["rgb_modes"]) {
        EXPECT_GT(row["cache_mb"].get<double>(), 0);
        if (row["terms"] == 6 * n * n) EXPECT_LT(row["worst_rel_error"].get<double>(), 1e-3) << row.dump();
    }
    // Per channel stores 4-byte terms, three lists: more bytes than one shared 8-byte list.
    EXPECT_GT(rgb["rgb_modes"][2]["cache_mb"].get<double>(), rgb["rgb_modes"][1]["cache_mb"].get<double>());

    CompressionSettings all;
    all.terms = 6 * n * n;
    const CompressedTransport c = compress(*t, all);
    const std::vector<int> ms = {0, 10, 100};
    const nlohmann::json lt = bench::benchLightTerms(*t, c, maps, ms);
    ASSERT_EQ(lt["light_terms"].size(), 3u);
    EXPECT_LT(lt["light_terms"][0]["worst_rel_error"].get<double>(), 1e-3);
    EXPECT_GT(lt["light_terms"][1]["worst_rel_error"].get<double>(),
              lt["light_terms"][2]["worst_rel_error"].get<double>());
}

}  // namespace
}  // namespace envy
