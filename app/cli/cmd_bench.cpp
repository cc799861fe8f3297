// envylight bench [--quick] [--json] [--cache DIR]: the speed and accuracy figures of
// docs/benchmarks.md, measured in one run on this machine.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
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
#include "core/util/heap_reserve.h"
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
    return precomputeTransport(scene, tracer, pixels, [](std::span<const uint32_t>, std::span<const Rgb>) {});
}

void say(bool json, const char* fmt, const std::string& what) {
    if (!json) std::printf(fmt, what.c_str());
    std::fflush(stdout);
}

long minorFaults() {
    rusage r{};
    getrusage(RUSAGE_SELF, &r);
    return r.ru_minflt;
}

/// graph_update_ms: on graphs/demo.envy, the time from a parameter change to the updated
/// preview image (the Render node's output), median of \p runs, each to a value not seen
/// before (a reverted value would be a cache hit, which is not what is measured here).
/// The last stage is the sky's Brightness; a Contrast is inserted after it to time a
/// contrast change there too. Both should only re-compose the layers' renders; the blur,
/// and the selection's ε, re-evaluate every node downstream and multiply the transport.
///
/// graph_update_detail.node_ms gives, per change, the median own time of each node that
/// re-ran (EvalOptions::timing), which shows where an update's time goes.
///
/// Before each change the bench waits for the heap reserve (core/util/heap_reserve.h) to
/// refill, as the time between a user's edits lets it; graph_update_detail records that
/// wait, and the page faults each update took, so a run without the reserve
/// (--no-heap-reserve) shows what it saves.
nlohmann::json benchGraphUpdate(const std::string& cacheDir, int runs, nlohmann::json& detail) {
    using namespace envy::nodes;
    Graph graph(builtinNodeRegistry(), loadGraph(sourcePath("graphs/demo.envy")));
    graph.setParam("scene", "cache_dir", ParamValue(cacheDir));
    graph.addNode("envy.Contrast", "bench_contrast");
    graph.disconnect({"sky_merge", "layers"});
    graph.connect({"sky_tint", "layers"}, {"bench_contrast", "layers"});
    graph.connect({"bench_contrast", "layers"}, {"sky_merge", "layers"});
    Evaluator evaluator;
    evaluator.evaluate(graph.data(), "render", "image", 1);  // warm: transport, PRT, layers
    nlohmann::json out;
    // Times \p runs changes made by set(i), each to a value not seen before.
    auto timeChanges = [&](const char* key, const std::function<void(int)>& set) {
        std::vector<double> ms, refillMs, faults;
        std::map<std::string, std::vector<double>> nodeMs;  // each node's own time, per run
        EvalOptions opts;
        opts.timing = [&](const std::string& node, double t) { nodeMs[node].push_back(t); };
        for (int i = 0; i < runs; ++i) {
            const auto w = Clock::now();
            HeapReserve::waitIdle();
            refillMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - w).count());
            set(i);
            const long f0 = minorFaults();
            const auto t = Clock::now();
            evaluator.evaluate(graph.data(), "render", "image", 1, opts);
            ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
            faults.push_back(double(minorFaults() - f0));
        }
        out[key] = bench::median(ms);
        for (auto& [node, t] : nodeMs) detail["node_ms"][key][node] = bench::median(t);
        detail["page_faults"][key] = bench::median(faults);
        detail["refill_wait_ms"][key] = bench::median(refillMs);
    };
    auto timeChange = [&](const char* key, const char* node, const char* param, double base, double step) {
        timeChanges(key, [&](int i) { graph.setParam(node, param, ParamValue(base + step * (i + 1))); });
    };
    // A stroke point of \p node's strokes, \p group's first stroke, moved one pixel right per run.
    auto timeStrokeMove = [&](const char* key, const char* node, const char* group) {
        const nlohmann::json original = std::get<JsonBlob>(graph.data().findNode(node)->param("strokes").constant()).json();
        timeChanges(key, [&](int i) {
            nlohmann::json s = original;
            s[group][0]["points"][0][0] = s[group][0]["points"][0][0].get<double>() + (i + 1);
            graph.setParam(node, "strokes", ParamValue(JsonBlob(s)));
        });
    };
    timeChange("brightness", "sky_tint", "scale", 1.0, 0.01);
    timeChange("contrast", "bench_contrast", "alpha", 1.0, 0.01);
    timeChange("blur", "shadow_blur", "size", 0.02, 0.001);
    timeChange("select_eps", "sky_select", "eps_scale", 1.0, 0.01);
    // Further changes, each re-running what follows it (docs/benchmarks.md).
    timeChange("shadow_contrast", "shadow_contrast", "alpha", 1.0, 0.05);
    timeChange("env_exposure", "env", "exposure", 0.0, 0.01);
    timeStrokeMove("highlight_target", "sun_move", "target");
    timeStrokeMove("sky_in_stroke", "sky_select", "in");
    detail["heap_reserve_mb"] = HeapReserve::running() ? double(HeapReserve::kDefaultHeadroom >> 20) : 0.0;
    return out;
}

/// The gui section: `envylight-gui --bench graphs/demo.envy` (app/gui/gui_bench.h) as a
/// subprocess, so this binary links no Qt. It runs on Qt's offscreen platform unless a
/// display is set (e.g. under xvfb-run). Returns its JSON, or a null gui_update_ms and why.
nlohmann::json benchGui(const std::string& cacheDir, int runs) {
    nlohmann::json out;
    out["gui_update_ms"] = nullptr;
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::filesystem::path gui = exe.parent_path() / "envylight-gui";
    if (ec || !std::filesystem::exists(gui)) {
        out["gui_update_note"] = "envylight-gui not found beside envylight (build it: the gui section needs Qt)";
        return out;
    }
    auto quoted = [](const std::string& s) {
        std::string q = "'";
        for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
    };
    std::string cmd = quoted(gui.string()) + " --bench " + quoted(sourcePath("graphs/demo.envy")) + " --runs " +
                      std::to_string(runs) + " --cache " + quoted(cacheDir);
    if (!std::getenv("DISPLAY")) cmd = "QT_QPA_PLATFORM=offscreen " + cmd;
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) throw Error("bench", "cannot run " + gui.string());
    std::string text;
    char buf[4096];
    while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) text.append(buf, n);
    const int status = ::pclose(pipe);
    if (status != 0) throw Error("bench", "gui section: " + gui.string() + " --bench failed (status " + std::to_string(status) + ")");
    // The JSON is its last line (Qt may print notes before it).
    const size_t start = text.rfind("{\"gui_update");
    if (start == std::string::npos) throw Error("bench", "gui section: no result from " + gui.string() + " --bench");
    return nlohmann::json::parse(text.substr(start));
}

/// The precompute at the demo's settings (\p built: the cache was just made, in
/// \p buildSeconds) and at the paper's (full runs only).
void benchPrecompute(const Scene& scene, bool built, double buildSeconds, bool quick, bool json, nlohmann::json& out) {
    PrecomputeStats demo = built ? PrecomputeStats{} : timePrecompute(scene);
    if (built) demo.seconds = buildSeconds;
    out["precompute_s"] = demo.seconds;
    out["precompute"] = {{"width", scene.camera.width},
                         {"light_face_res", scene.transport.lightFaceRes},
                         {"samples_per_pixel", scene.transport.samplesPerPixel},
                         {"occlusion_rays", demo.occlusionRays},
                         {"rays_per_s", demo.raysPerSecond()},
                         {"note", built ? "cache built (rows written to disk)" : "rows traced and discarded"}};
    out["precompute_paper_s"] = nullptr;
    if (quick) return;
    Scene paper = scene;
    paper.transport.lightFaceRes = 64;
    say(json, "precompute (%s settings: 256², 6×64², 9 spp)…\n", "paper");
    const PrecomputeStats s = timePrecompute(paper);
    out["precompute_paper_s"] = s.seconds;
    out["precompute_paper"] = {{"occlusion_rays", s.occlusionRays}, {"rays_per_s", s.raysPerSecond()}};
}

/// Relight at the paper's settings, on a synthetic transport of the paper's size.
void benchRelight(const std::vector<bench::NamedMap>& maps, const bench::BenchSettings& settings, bool quick,
                  nlohmann::json& out) {
    const int paperPixels = quick ? 64 : 256, paperN = quick ? 8 : 64;
    const SyntheticTransport synthetic(paperPixels, paperPixels, paperN);
    bench::BenchSettings timing = settings;
    timing.errorTerms = {};
    nlohmann::json relight = bench::runBench(synthetic, std::span(maps).first(1), timing);
    for (const char* k : {"relight_ms", "relight_dense_ms", "relight_bound_ms", "cache_mb"}) out[k] = relight[k];
    out["relight"] = relight;
}

/// Selection and every edit (core/edit/edit_benchmark.h).
void benchSelectionAndEdits(bool quick, nlohmann::json& out) {
    bench::EditBenchmarkOptions options;
    if (quick) {
        options.editFaceRes = 16;
        options.lightFaceRes = 4;
        options.imageSize = 32;
        options.strokePixels = 40;
        options.repeats = 2;
        options.blurK = {10, 1000};
    }
    nlohmann::json edits = bench::benchEdits(options);
    out["select_ms"] = edits["select_ms"];
    out["edit_ms"] = edits["edit_ms"];
    out["edits"] = edits;
}

/// The sections named by --only ("" = all of them); throws envy::Error for an unknown one.
std::set<std::string> benchSections(const std::string& only) {
    const std::set<std::string> all = {"precompute", "relight", "error", "edits", "graph", "gui"};
    if (only.empty()) return all;
    std::set<std::string> out;
    std::stringstream list(only);
    for (std::string s; std::getline(list, s, ',');) {
        if (!all.count(s))
            throw Error("bench", "--only: unknown section '" + s + "' (sections: precompute, relight, error, edits, graph, gui)");
        out.insert(s);
    }
    return out;
}

/// The human-readable summary of what was measured.
void printSummary(const nlohmann::json& out, const std::vector<int>& errorTerms) {
    const bool quick = out["quick"].get<bool>();
    if (out.contains("precompute_s")) {
        std::printf("\nprecompute            %.1f s (%s settings)", out["precompute_s"].get<double>(), quick ? "quick" : "demo");
        if (!out["precompute_paper_s"].is_null()) std::printf(", %.1f s (paper settings)", out["precompute_paper_s"].get<double>());
    }
    if (out.contains("relight_ms"))
        std::printf("\nrelight (PRT)         %.2f ms   dense exact %.1f ms   bound %.2f ms   cache %.0f MB",
                    out["relight_ms"].get<double>(), out["relight_dense_ms"].get<double>(),
                    out["relight_bound_ms"].get<double>(), out["cache_mb"].get<double>());
    if (out.contains("prt_rel_error")) {
        std::printf("\nPRT relative L2 error");
        for (int terms : errorTerms) {
            const std::string k = std::to_string(terms);
            if (out["prt_rel_error"].contains(k))
                std::printf("  %s terms: %.3f%%", k.c_str(), 100 * out["prt_rel_error"][k].get<double>());
        }
    }
    if (out.contains("select_ms"))
        std::printf("\nselection             %s ms\nedits                 %s ms", out["select_ms"].dump().c_str(),
                    out["edit_ms"].dump().c_str());
    if (out.contains("graph_update_ms")) std::printf("\ngraph updates         %s ms", out["graph_update_ms"].dump().c_str());
    if (out.contains("gui_update_ms") && !out["gui_update_ms"].is_null())
        std::printf("\nGUI updates (%s)     %s ms", out["gui_update_detail"]["platform"].get<std::string>().c_str(),
                    out["gui_update_ms"].dump().c_str());
    if (out.contains("graph_update_detail"))
        std::printf("\n  page faults         %s\n  reserve refill wait %s ms (heap reserve %s MB)",
                    out["graph_update_detail"]["page_faults"].dump().c_str(),
                    out["graph_update_detail"]["refill_wait_ms"].dump().c_str(),
                    out["graph_update_detail"]["heap_reserve_mb"].dump().c_str());
    std::printf("\n");
}

}  // namespace

int runBench(const std::vector<std::string>& argv) {
    Args args("bench", argv, {{"--cache", 1}, {"--only", 1}}, {"--quick", "--json", "--no-heap-reserve"});
    if (args.helpRequested()) {
        std::puts("usage: envylight bench [--quick] [--json] [--cache DIR] [--only SECTION[,SECTION…]]\n"
                  "Measures precompute, relight (wavelet PRT and dense exact), the memory-bandwidth\n"
                  "bound, PRT error against the exact render, selection and edit times, and graph\n"
                  "updates, in the node graph and through the GUI's widgets (envylight-gui --bench).\n"
                  "--quick runs tiny versions of everything (seconds; a smoke test); --json\n"
                  "prints one JSON object; --only runs some of the sections precompute, relight,\n"
                  "error, edits, graph, gui. --no-heap-reserve runs without the touched heap reserve\n"
                  "that `render GRAPH` keeps (to see what first-touch page faults cost here).");
        return 0;
    }
    if (!args.has("--no-heap-reserve")) HeapReserve::start();
    const bool quick = args.has("--quick"), json = args.has("--json");
    const std::set<std::string> sections = benchSections(args.get("--only", ""));
    auto want = [&](const char* section) { return sections.count(section) > 0; };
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
    bench::BenchSettings settings;
    if (quick) {
        settings.runs = 3;
        settings.denseRuns = 1;
        settings.errorTerms = {100, 200, 500, 1000};
        settings.bandwidthArrayBytes = size_t(16) << 20;
    }

    std::string warning;
    std::shared_ptr<const TransportSource> transport;
    if (want("precompute") || want("error")) {
        if (want("precompute")) say(json, "precompute (%s settings)…\n", quick ? "quick" : "demo");
        const auto t0 = Clock::now();
        bool built = false;
        transport = TransportCache::openOrBuild(scene, cacheDir, {}, &built, &warning);
        const double buildSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
        if (want("precompute")) benchPrecompute(scene, built, buildSeconds, quick, json, out);
    }
    if (want("relight")) {
        say(json, "relight (%s)…\n", quick ? "quick" : "paper settings, synthetic transport");
        benchRelight(maps, settings, quick, out);
    }
    if (want("error")) {
        say(json, "PRT error on the %s transport…\n", "real");
        nlohmann::json error = bench::benchError(*transport, maps, settings.errorTerms, settings.compression);
        out["prt_rel_error"] = error["prt_rel_error"];
        out["prt_rel_error_by_map"] = error["prt_rel_error_by_map"];
        out["prt_error_transport"] = {{"width", transport->width()}, {"light_face_res", transport->lightFaceRes()}};
    }
    if (want("edits")) {
        say(json, "selection and edits…\n", "");
        benchSelectionAndEdits(quick, out);
    }
    if (!warning.empty()) out["warnings"].push_back(warning);
    if (want("graph")) {
        // The layer DAG: parameter change → updated preview (needs the demo's full transport).
        if (!quick) say(json, "graph updates on %s…\n", "graphs/demo.envy");
        if (quick) {
            out["graph_update_ms"] = nullptr;
        } else {
            nlohmann::json detail;
            out["graph_update_ms"] = benchGraphUpdate(cacheDir, 7, detail);
            out["graph_update_detail"] = detail;
        }
    }

    if (want("gui")) {
        // Parameter change → the viewer's repaint, through the real window (needs the demo's
        // full transport, like the graph section).
        if (quick) {
            out["gui_update_ms"] = nullptr;
        } else {
            say(json, "GUI updates on %s…\n", "graphs/demo.envy");
            const nlohmann::json gui = benchGui(cacheDir, 7);
            for (auto it = gui.begin(); it != gui.end(); ++it) out[it.key()] = it.value();
        }
    }

    if (json)
        std::printf("%s\n", out.dump(2).c_str());
    else
        printSummary(out, settings.errorTerms);
    return 0;
}

}  // namespace envy::cli
