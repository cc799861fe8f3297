// `envylight bench --quick --json` as the smoke test the PRT issue asks for: it runs every
// measurement at tiny sizes and must print one JSON object carrying every documented key
// with sane values (docs/benchmarks.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/app/cli_test_util.h"

namespace envy::test {
namespace {

TEST(CliBench, QuickJsonHasEveryKey) {
    if (!std::filesystem::exists(std::filesystem::path(ENVY_SAMPLES_DIR) / "hdri" / "sunset.exr"))
        GTEST_SKIP() << "no sample data in " << ENVY_SAMPLES_DIR;
    CliSandbox box;
    const CliRun r = box.run({"bench", "--quick", "--json", "--cache", box.file("cache")}, 300);
    expectSuccess(r);
    const auto j = nlohmann::json::parse(r.out);  // throws (fails the test) on invalid JSON
    for (const char* key : {"relight_ms", "relight_dense_ms", "relight_bound_ms", "precompute_s", "precompute_paper_s",
                            "cache_mb", "prt_rel_error", "select_ms", "edit_ms"})
        EXPECT_TRUE(j.contains(key)) << key << " missing from\n" << r.out;
    EXPECT_GT(j["relight_ms"].get<double>(), 0);
    EXPECT_GT(j["relight_dense_ms"].get<double>(), 0);
    EXPECT_GT(j["relight_bound_ms"].get<double>(), 0);
    EXPECT_GT(j["cache_mb"].get<double>(), 0);
    // Error at each term count, and it does not grow with more terms.
    double previous = 1e9;
    for (const char* terms : {"100", "200", "500", "1000"}) {
        ASSERT_TRUE(j["prt_rel_error"].contains(terms)) << terms;
        const double e = j["prt_rel_error"][terms].get<double>();
        EXPECT_GE(e, 0);
        EXPECT_LE(e, previous * 1.0001 + 1e-9) << terms;
        previous = e;
    }
    for (const char* op : {"brightness", "contrast", "rotate", "translate_highlight", "translate_shadow", "blur",
                           "sharpen", "fill_in"})
        EXPECT_TRUE(j["edit_ms"].contains(op)) << op;
    EXPECT_TRUE(j["select_ms"].contains("cold"));
    EXPECT_TRUE(j["select_ms"].contains("warm"));
}

TEST(CliBench, OnlyRunsTheSectionsNamed) {
    if (!std::filesystem::exists(std::filesystem::path(ENVY_SAMPLES_DIR) / "hdri" / "sunset.exr"))
        GTEST_SKIP() << "no sample data in " << ENVY_SAMPLES_DIR;
    CliSandbox box;
    const CliRun r =
        box.run({"bench", "--quick", "--json", "--only", "edits", "--no-heap-reserve", "--cache", box.file("cache")}, 300);
    expectSuccess(r);
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j.contains("select_ms")) << r.out;
    EXPECT_TRUE(j.contains("edit_ms")) << r.out;
    for (const char* key : {"relight_ms", "precompute_s", "prt_rel_error", "graph_update_ms", "gui_update_ms"})
        EXPECT_FALSE(j.contains(key)) << key << " in\n" << r.out;
    size_t transports = 0;  // no precompute was asked for
    for (const auto& e : std::filesystem::directory_iterator(box.file("cache"))) transports += e.path().extension() == ".envt";
    EXPECT_EQ(transports, 0u);
    expectUserError(box.run({"bench", "--only", "edits,relite"}),
                    {"--only: unknown section 'relite' (sections: precompute, relight, error, edits, graph, gui)"});
}

}  // namespace
}  // namespace envy::test
