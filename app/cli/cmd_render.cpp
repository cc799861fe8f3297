// envylight precompute SCENE [--frame F | --frames A-B] [--cache DIR]
// envylight render SCENE --env MAP [--frame F | --frames A-B] [--out DIR] [--cache DIR]
//                        [--env-rotate-deg X Y Z] [display options]
// (envylight render GRAPH.envy … is in cmd_graph.cpp)
//
// A scene file is read once (a SceneDescription) and evaluated at each frame asked; frames
// whose scenes are the same (a static scene, held keys) share one transport cache file, and
// consecutive ones one open cache.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include "app/cli/args.h"
#include "app/cli/display_options.h"
#include "core/edit/warp.h"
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
#include "nodes/paths.h"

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

/// Frames first..last of a scene command, and whether a range was asked for (--frames).
struct Frames {
    int first = kDefaultSceneFrame;
    int last = kDefaultSceneFrame;
    bool range = false;
    bool asked = false;  ///< --frame or --frames given
};

/// --frame F or --frames A-B (args.h); frame 1 when neither is given.
Frames framesOf(const Args& args) {
    Frames f;
    if (args.has("--frame") && args.has("--frames"))
        throw Error("--frames", "give --frame F (one frame) or --frames A-B (a range), not both");
    if (args.has("--frame")) {
        f.first = f.last = parseFrameNumber("--frame", args.get("--frame"), args.get("--frame"));
        f.asked = true;
    } else if (args.has("--frames")) {
        std::tie(f.first, f.last) = parseFrameRange(args.get("--frames"));
        f.range = f.asked = true;
    }
    return f;
}

/// "frame 3: " where frames matter (an animated scene, or frames asked for), else "".
std::string framePrefix(const Frames& frames, const SceneDescription& d, int frame) {
    return frames.asked || d.animated() ? "frame " + std::to_string(frame) + ": " : std::string();
}

/// Says how to reach the other frames when an animated scene was used at frame 1 unasked.
void noteAnimation(const Frames& frames, const SceneDescription& d, const char* verb) {
    if (frames.asked || !d.animated()) return;
    const KeyRange r = *d.keyRange();
    std::printf("note: the scene is animated (keys on frames %d-%d); this %s frame %d (--frame F, --frames A-B)\n",
                r.first, r.last, verb, frames.first);
}

/// The transports of a run over frames: the last one opened is kept, so consecutive frames
/// with the same scene (a static scene, held keys) use it without opening the file again.
class TransportsOverFrames {
public:
    explicit TransportsOverFrames(std::string cacheDir) : cacheDir_(std::move(cacheDir)) {}
    std::shared_ptr<TransportCache> at(const Scene& scene, const std::string& prefix) {
        const uint64_t key = TransportCache::keyFor(scene);
        if (last_ && key == lastKey_) {
            std::printf("%ssame transport as frame %d (%s)\n", prefix.c_str(), lastFrame_, last_->path().c_str());
        } else {
            std::fputs(prefix.c_str(), stdout);
            last_ = transportFor(scene, cacheDir_);
            lastKey_ = key;
            lastFrame_ = scene.frame;
        }
        return last_;
    }

private:
    std::string cacheDir_;
    std::shared_ptr<TransportCache> last_;
    uint64_t lastKey_ = 0;
    int lastFrame_ = 0;
};

}  // namespace

int runPrecompute(const std::vector<std::string>& argv) {
    Args args("precompute", argv, {{"--cache", 1}, {"--frame", 1}, {"--frames", 1}}, {});
    if (args.helpRequested()) {
        std::puts("usage: envylight precompute SCENE [--frame F | --frames A-B] [--cache DIR]\n"
                  "Traces the scene's light transport (Embree) and stores it in the cache folder\n"
                  "(default: $ENVY_CACHE_DIR, else $XDG_CACHE_HOME/envylight, else ~/.cache/envylight).\n"
                  "A valid cache is reused; a stale or corrupt one is rebuilt with a warning.\n"
                  "  --frame F     the frame of an animated scene (default 1)\n"
                  "  --frames A-B  every frame from A to B; frames that look the same share one cache");
        return 0;
    }
    args.requirePositional({"SCENE"});
    const Frames frames = framesOf(args);
    const auto description = loadSceneDescription(args.positional()[0]);
    TransportsOverFrames transports(args.get("--cache"));
    for (int f = frames.first; f <= frames.last; ++f)
        transports.at(description->at(f), framePrefix(frames, *description, f));
    noteAnimation(frames, *description, "precomputed");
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
                                                  {"--name", 1}, {"--background", 1}, {"--frame", 1}, {"--frames", 1}}),
              {});
    if (args.helpRequested()) {
        std::printf("usage: envylight render SCENE --env MAP [--frame F | --frames A-B] [--out DIR] [--cache DIR]\n"
                    "                        [--name NAME] [--env-rotate-deg X Y Z] [--background sharp|light]\n"
                    "                        [display options]\n"
                    "Renders the scene lit by MAP exactly (B = T·L over the stored transport) and writes\n"
                    "DIR/NAME.exr (linear radiance) and DIR/NAME.png (through OpenColorIO).\n"
                    "Defaults: --out out/render, --name the scene file's stem. --background sharp\n"
                    "(default) shows the map behind the scene at its own resolution; light shows it\n"
                    "as the transport sees it (at the light resolution).\n"
                    "  --frame F     the frame of an animated scene (default 1)\n"
                    "  --frames A-B  every frame from A to B, written DIR/NAME.0001.exr, … ('#'s in NAME\n"
                    "                place the number)\n%s",
                    displayOptionHelp());
        return 0;
    }
    args.requirePositional({"SCENE"});
    if (!args.has("--env")) throw Error("render", "--env MAP is required (an EXR or .hdr environment map)");
    const std::string scenePath = args.positional()[0];
    const Frames frames = framesOf(args);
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
    const auto description = loadSceneDescription(scenePath);
    const int n = description->transport().lightFaceRes;
    // The file's own resolution: the light is box-filtered from it, the background drawn from it.
    CubeMap env = loadEnvMap(args.get("--env"));
    if (env.faceRes() < n) env = resample(env, n);
    if (args.has("--env-rotate-deg")) {
        const std::vector<float> r = args.getFloats("--env-rotate-deg");
        env = rotateMap(env, eulerXyzDegrees(Vec3(r[0], r[1], r[2])));  // core/edit/warp.h
    }

    // A range writes NAME.0001.exr, … (as graph writers' '####'); a name with its own '#'s
    // places the number there.
    std::string name = args.get("--name", sceneStem(scenePath));
    if (frames.range && !nodes::hasFramePattern(name)) name += ".####";
    TransportsOverFrames transports(args.get("--cache"));
    const auto total = Clock::now();
    for (int f = frames.first; f <= frames.last; ++f) {
        const Scene scene = description->at(f);
        const std::string prefix = framePrefix(frames, *description, f);
        auto transport = transports.at(scene, prefix);

        const auto start = Clock::now();
        ImageRgb image = renderExact(*transport, env, terminalProgress("render"));
        if (background == "sharp") drawSharpBackground(image, *transport, scene.camera, env);
        const double renderSeconds = secondsSince(start);

        const std::string stem = outDir + "/" + nodes::expandFramePattern(name, f);
        const std::string exr = stem + ".exr", png = stem + ".png";
        writeExr(exr, image, EnvmapLayout::None, ExrPixelType::Float);
        writePng(png, image, display);
        std::printf("%srendered %d×%d exactly (T·L) in %.3f s\n%swrote %s\n%swrote %s (%s / %s)\n", prefix.c_str(),
                    image.width, image.height, renderSeconds, prefix.c_str(), exr.c_str(), prefix.c_str(), png.c_str(),
                    display.display().c_str(), display.view().c_str());
    }
    if (frames.range)
        std::printf("rendered %d frames in %.2f s\n", frames.last - frames.first + 1, secondsSince(total));
    noteAnimation(frames, *description, "rendered");
    return 0;
}

}  // namespace envy::cli
