// envylight precompute SCENE [--cache DIR]
// envylight render SCENE --env MAP [--out DIR] [--cache DIR] [--env-rotate-deg X Y Z] [display options]
// (envylight render GRAPH.envy … is in cmd_graph.cpp)
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/cli/args.h"
#include "app/cli/display_options.h"
#include "core/envmap/convert.h"
#include "core/envmap/envmap_io.h"
#include "core/image/exr_io.h"
#include "core/image/png_io.h"
#include "core/scene/scene_loader.h"
#include "core/transport/background.h"
#include "core/transport/render_exact.h"
#include "core/transport/transport_cache.h"
#include "core/util/error.h"
#include "core/util/progress.h"

namespace envy::cli {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Opens (or builds) the scene's transport, printing what happened and how long it took.
std::shared_ptr<TransportCache> transportFor(const Scene& scene, const std::string& cacheDir) {
    const auto start = Clock::now();
    bool built = false;
    std::string warning;
    auto cache = TransportCache::openOrBuild(scene, cacheDir, terminalProgress("precompute"), &built, &warning);
    if (!warning.empty()) std::fprintf(stderr, "envylight: warning: %s\n", warning.c_str());
    std::printf("%s transport %s in %.2f s (%d×%d pixels, light 6×%d², %d spp)\n", built ? "computed" : "loaded",
                cache->path().c_str(), secondsSince(start), cache->width(), cache->height(), cache->lightFaceRes(),
                scene.transport.samplesPerPixel);
    return cache;
}

/// "graphs/scenes/bunny.scene.json" → "bunny": the file name less ".scene.json" or ".json".
std::string sceneStem(const std::string& path) {
    std::string name = std::filesystem::path(path).filename().string();
    for (const char* suffix : {".scene.json", ".json"}) {
        const std::string s = suffix;
        if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
            return name.substr(0, name.size() - s.size());
    }
    return name;
}

}  // namespace

int runPrecompute(const std::vector<std::string>& argv) {
    Args args("precompute", argv, {{"--cache", 1}}, {});
    if (args.helpRequested()) {
        std::puts("usage: envylight precompute SCENE [--cache DIR]\n"
                  "Traces the scene's light transport (Embree) and stores it in the cache folder\n"
                  "(default: $ENVY_CACHE_DIR, else $XDG_CACHE_HOME/envylight, else ~/.cache/envylight).\n"
                  "A valid cache is reused; a stale or corrupt one is rebuilt with a warning.");
        return 0;
    }
    args.requirePositional({"SCENE"});
    const Scene scene = loadScene(args.positional()[0]);
    transportFor(scene, args.get("--cache"));
    return 0;
}

int runGraphRender(const std::vector<std::string>& argv);  // cmd_graph.cpp

/// Whether \p arg names a graph file (render and info hand those to cmd_graph.cpp).
bool isGraphPath(const std::string& arg) { return arg.size() > 5 && arg.compare(arg.size() - 5, 5, ".envy") == 0; }

int runRender(const std::vector<std::string>& argv) {
    // `render GRAPH.envy …` evaluates a node graph; scenes end in .json.
    for (const std::string& a : argv)
        if (isGraphPath(a)) return runGraphRender(argv);
    Args args("render", argv, withDisplayOptions({{"--env", 1}, {"--out", 1}, {"--cache", 1}, {"--env-rotate-deg", 3},
                                                  {"--name", 1}, {"--background", 1}}),
              {});
    if (args.helpRequested()) {
        std::printf("usage: envylight render SCENE --env MAP [--out DIR] [--cache DIR] [--name NAME]\n"
                    "                        [--env-rotate-deg X Y Z] [--background sharp|light]\n"
                    "                        [display options]\n"
                    "Renders the scene lit by MAP exactly (B = T·L over the stored transport) and writes\n"
                    "DIR/NAME.exr (linear radiance) and DIR/NAME.png (through OpenColorIO).\n"
                    "Defaults: --out out/render, --name the scene file's stem. --background sharp\n"
                    "(default) shows the map behind the scene at its own resolution; light shows it\n"
                    "as the transport sees it (at the light resolution).\n%s",
                    displayOptionHelp());
        return 0;
    }
    args.requirePositional({"SCENE"});
    if (!args.has("--env")) throw Error("render", "--env MAP is required (an EXR or .hdr environment map)");
    const std::string scenePath = args.positional()[0];
    const std::string background = args.get("--background", "sharp");
    if (background != "sharp" && background != "light")
        throw Error("render", "--background must be 'sharp' or 'light', got '" + background + "'");
    const DisplayTransform display(displaySettingsFrom(args));  // fail early on bad display options
    const std::string outDir = args.get("--out", "out/render");
    {
        std::error_code ec;
        std::filesystem::create_directories(outDir, ec);
        if (ec) throw Error(outDir, "cannot create the output directory (" + ec.message() + ")");
    }
    const Scene scene = loadScene(scenePath);
    const int n = scene.transport.lightFaceRes;
    // The file's own resolution: the light is box-filtered from it, the background drawn from it.
    CubeMap env = loadEnvMap(args.get("--env"));
    if (env.faceRes() < n) env = resample(env, n);
    if (args.has("--env-rotate-deg")) {
        const std::vector<float> r = args.getFloats("--env-rotate-deg");
        env = rotate(env, eulerXyzDegrees(Vec3(r[0], r[1], r[2])));
    }
    auto transport = transportFor(scene, args.get("--cache"));

    const auto start = Clock::now();
    ImageRgb image = renderExact(*transport, env, terminalProgress("render"));
    if (background == "sharp") drawSharpBackground(image, *transport, scene.camera, env);
    const double renderSeconds = secondsSince(start);

    const std::string name = args.get("--name", sceneStem(scenePath));
    const std::string exr = outDir + "/" + name + ".exr", png = outDir + "/" + name + ".png";
    writeExr(exr, image, EnvmapLayout::None, ExrPixelType::Float);
    writePng(png, image, display);
    std::printf("rendered %d×%d exactly (T·L) in %.3f s\nwrote %s\nwrote %s (%s / %s)\n", image.width, image.height,
                renderSeconds, exr.c_str(), png.c_str(), display.display().c_str(), display.view().c_str());
    return 0;
}

}  // namespace envy::cli
