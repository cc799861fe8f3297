// envylight bench [--quick] [--json] [--cache DIR]: the speed and accuracy figures of
// docs/benchmarks.md, measured in one run on this machine.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/cli/args.h"
#include "core/edit/edit_benchmark.h"
#include "core/envmap/envmap_io.h"
#include "core/prt/prt_benchmark.h"
#include "core/prt/synthetic_transport.h"
#include "core/scene/raytracer.h"
#include "core/scene/scene_loader.h"
#include "core/transport/precompute.h"
#include "core/transport/transport_cache.h"
#include "core/util/error.h"
#include "nodes/evaluator.h"
#include "nodes/graph.h"
#include "nodes/graph_file.h"

namespace envy::cli {

namespace {

using Clock = std::chrono::steady_clock;

std::string sourcePath(const std::string& relative) {
    // The bench runs from the repository (./run.sh, ./test.sh); find the sample data from
    // the working directory or from the binary's location (build/bin/ → ../../).
    if (std::filesystem::exists(relative)) return relative;
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const auto p = exe.parent_path().parent_path().parent_path() / relative;
        if (std::filesystem::exists(p)) return p.string();
    }
    throw Error(relative, "not found (run the bench from the repository after ./run.sh has fetched the samples)");
}

/// Traces \p scene's transport, discarding the rows: the precompute time alone.
PrecomputeStats timePrecompute(const Scene& scene) {
    const RayTracer tracer(scene);
    std::vector<PixelSample> pixels(size_t(scene.camera.width) * size_t(scene.camera.height));
    return precomputeTransport(scene, tracer, pixels, [](uint32_t, uint32_t, std::span<const Rgb>) {});
}

void say(bool json, const char* fmt, const std::string& what) {
    if (!json) std::printf(fmt, what.c_str());
    std::fflush(stdout);
}

/// graph_update_ms: on graphs/demo.envy, the time from a parameter change to the updated
/// preview image (the Render node's output), median of \p runs, each to a value not seen
/// before (a reverted value would be a cache hit, which is not what is measured here).
nlohmann::json benchGraphUpdate(const std::string& cacheDir, int runs) {
    using namespace envy::nodes;
    Graph graph(builtinNodeRegistry(), loadGraph(sourcePath("graphs/demo.envy")));
    graph.setParam("scene", "cache_dir", ParamValue(cacheDir));
    Evaluator evaluator;
    evaluator.evaluate(graph.data(), "render", "image", 1);  // warm: transport, PRT, layers
    auto timeChange = [&](const char* node, const char* param, double base, double step) {
        std::vector<double> ms;
        for (int i = 0; i < runs; ++i) {
            graph.setParam(node, param, ParamValue(base + step * (i + 1)));
            const auto t = Clock::now();
            evaluator.evaluate(graph.data(), "render", "image", 1);
            ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
        }
        return bench::median(ms);
    };
    nlohmann::json out;
    out["brightness"] = timeChange("sky_tint", "scale", 1.0, 0.01);
    out["blur"] = timeChange("shadow_blur", "size", 0.02, 0.001);
    return out;
}

}  // namespace

int runBench(const std::vector<std::string>& argv) {
    Args args("bench", argv, {{"--cache", 1}}, {"--quick", "--json"});
    if (args.helpRequested()) {
        std::puts("usage: envylight bench [--quick] [--json] [--cache DIR]\n"
                  "Measures precompute, relight (wavelet PRT and dense exact), the memory-bandwidth\n"
                  "bound, PRT error against the exact render, selection and edit times. --quick runs\n"
                  "tiny versions of everything (seconds; a smoke test); --json prints one JSON object.");
        return 0;
    }
    const bool quick = args.has("--quick"), json = args.has("--json");
    std::string cacheDir = args.get("--cache", TransportCache::defaultCacheDir() + "/bench");
    std::filesystem::create_directories(cacheDir);
    nlohmann::json out;
    out["machine"] = {{"threads", std::thread::hardware_concurrency()}};
    out["quick"] = quick;

    // --- the scene and maps -----------------------------------------------------------
    Scene scene = loadScene(sourcePath("graphs/scenes/bunny-sunset.scene.json"));
    if (quick) {
        scene.camera.width = scene.camera.height = 48;
        scene.transport.lightFaceRes = 8;
        scene.transport.samplesPerPixel = 1;
    }
    std::vector<bench::NamedMap> maps;
    for (const char* name : {"sunset", "forest", "interior"})
        maps.push_back({name, loadEnvMap(sourcePath(std::string("data/samples/hdri/") + name + ".exr"), 128)});

    // --- precompute at the demo's settings, and the paper's ----------------------------
    say(json, "precompute (%s settings)…\n", quick ? "quick" : "demo");
    const auto t0 = Clock::now();
    bool built = false;
    std::string warning;
    auto transport = TransportCache::openOrBuild(scene, cacheDir, {}, &built, &warning);
    PrecomputeStats demoStats = built ? PrecomputeStats{} : timePrecompute(scene);
    if (built) demoStats.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    out["precompute_s"] = demoStats.seconds;
    out["precompute"] = {{"width", scene.camera.width},
                         {"light_face_res", scene.transport.lightFaceRes},
                         {"samples_per_pixel", scene.transport.samplesPerPixel},
                         {"occlusion_rays", demoStats.occlusionRays},
                         {"rays_per_s", demoStats.raysPerSecond()},
                         {"note", built ? "cache built (rows written to disk)" : "rows traced and discarded"}};
    if (!quick) {
        Scene paper = scene;
        paper.transport.lightFaceRes = 64;
        say(json, "precompute (%s settings: 256², 6×64², 9 spp)…\n", "paper");
        const PrecomputeStats s = timePrecompute(paper);
        out["precompute_paper_s"] = s.seconds;
        out["precompute_paper"] = {{"occlusion_rays", s.occlusionRays}, {"rays_per_s", s.raysPerSecond()}};
    } else {
        out["precompute_paper_s"] = nullptr;
    }

    // --- relight at the paper's settings (synthetic transport of the paper's size) ------
    bench::BenchSettings settings;
    if (quick) {
        settings.runs = 3;
        settings.denseRuns = 1;
        settings.errorTerms = {100, 200, 500, 1000};
        settings.bandwidthArrayBytes = size_t(16) << 20;
    }
    say(json, "relight (%s)…\n", quick ? "quick" : "paper settings, synthetic transport");
    const int paperPixels = quick ? 64 : 256, paperN = quick ? 8 : 64;
    const SyntheticTransport synthetic(paperPixels, paperPixels, paperN);
    bench::BenchSettings timing = settings;
    timing.errorTerms = {};
    nlohmann::json relight = bench::runBench(synthetic, std::span(maps).first(1), timing);
    for (const char* k : {"relight_ms", "relight_dense_ms", "relight_bound_ms", "cache_mb"}) out[k] = relight[k];
    out["relight"] = relight;

    // --- PRT error against the exact render, on the real transport ----------------------
    say(json, "PRT error on the %s transport…\n", "real");
    nlohmann::json error = bench::benchError(*transport, maps, settings.errorTerms, settings.compression);
    out["prt_rel_error"] = error["prt_rel_error"];
    out["prt_rel_error_by_map"] = error["prt_rel_error_by_map"];
    out["prt_error_transport"] = {{"width", transport->width()}, {"light_face_res", transport->lightFaceRes()}};

    // --- selection and edits -------------------------------------------------------------
    say(json, "selection and edits…\n", "");
    bench::EditBenchmarkOptions editOptions;
    if (quick) {
        editOptions.editFaceRes = 16;
        editOptions.lightFaceRes = 4;
        editOptions.imageSize = 32;
        editOptions.strokePixels = 40;
        editOptions.repeats = 2;
        editOptions.blurK = {10, 1000};
    }
    nlohmann::json edits = bench::benchEdits(editOptions);
    out["select_ms"] = edits["select_ms"];
    out["edit_ms"] = edits["edit_ms"];
    out["edits"] = edits;
    if (!warning.empty()) out["warnings"].push_back(warning);

    // --- the layer DAG: parameter change → updated preview -----------------------------
    if (!quick) {
        say(json, "graph updates on %s…\n", "graphs/demo.envy");
        out["graph_update_ms"] = benchGraphUpdate(cacheDir, 7);
    } else {
        out["graph_update_ms"] = nullptr;  // needs the demo's full transport
    }

    if (json) {
        std::printf("%s\n", out.dump(2).c_str());
    } else {
        std::printf("\nprecompute            %.1f s (%s settings)", out["precompute_s"].get<double>(),
                    quick ? "quick" : "demo");
        if (!quick) std::printf(", %.1f s (paper settings)", out["precompute_paper_s"].get<double>());
        std::printf("\nrelight (PRT)         %.2f ms   dense exact %.1f ms   bound %.2f ms   cache %.0f MB\n",
                    out["relight_ms"].get<double>(), out["relight_dense_ms"].get<double>(),
                    out["relight_bound_ms"].get<double>(), out["cache_mb"].get<double>());
        std::printf("PRT relative L2 error");
        for (int terms : settings.errorTerms) {
            const std::string k = std::to_string(terms);
            if (out["prt_rel_error"].contains(k))
                std::printf("  %s terms: %.3f%%", k.c_str(), 100 * out["prt_rel_error"][k].get<double>());
        }
        std::printf("\nselection             %s ms\nedits                 %s ms\ngraph updates         %s ms\n",
                    out["select_ms"].dump().c_str(), out["edit_ms"].dump().c_str(),
                    out["graph_update_ms"].dump().c_str());
    }
    return 0;
}

}  // namespace envy::cli
