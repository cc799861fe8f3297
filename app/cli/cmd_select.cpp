// envylight select SCENE --env MAP --strokes STROKES.json [--kind highlight|shadow|auto]
//   [--channels rgb|luminance] [--fill-in] [--eps-scale X] [--out DIR] [--edit-res N]
//   [--layout latlong|cube] [--cache DIR] [display options]
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/cli/args.h"
#include "app/cli/display_options.h"
#include "core/edit/selection.h"
#include "core/envmap/convert.h"
#include "core/envmap/envmap_io.h"
#include "core/image/png_io.h"
#include "core/scene/scene_loader.h"
#include "core/transport/render_exact.h"
#include "core/transport/transport_cache.h"
#include "core/util/error.h"
#include "core/util/progress.h"

namespace envy::cli {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

const char* kUsage =
    "usage: envylight select SCENE --env MAP --strokes STROKES.json [--kind highlight|shadow|auto]\n"
    "                        [--channels rgb|luminance] [--fill-in] [--eps-scale X] [--out DIR]\n"
    "                        [--edit-res N] [--layout latlong|cube] [--cache DIR] [display options]\n"
    "Splits MAP into the foreground that makes the lighting feature marked by the strokes' in\n"
    "and out groups and the background (§3.1 of the paper; L = fg + bg exactly), and writes\n"
    "DIR/fg.exr, bg.exr, mask.exr, delta.exr (maps), render_fg.png, render_bg.png,\n"
    "render_sum.png (the scene lit by each layer) and delta.png (Δ as the paper's Fig. 2:\n"
    "green where the in stroke gets more light, red where less; top and bottom hemispheres).\n"
    "  --kind        feature kind (default auto: the brighter stroke is the feature)\n"
    "  --channels    rgb: a mask per channel (the paper); luminance: one mask for all three\n"
    "  --fill-in     fill the background's holes (§3.1 fill-in)\n"
    "  --eps-scale   scale of ε = 0.2·L̄·ρ̄ (default 1)\n"
    "  --out         output folder (default out/select)\n"
    "  --edit-res    cube face size of the edit (default 128, the paper's)\n"
    "  --layout      layout of the written maps (default latlong)\n"
    "  --cache       transport cache folder (see precompute)\n";

void writeRender(const std::string& path, const TransportSource& transport, const CubeMap& layer,
                 const DisplayTransform& display) {
    writePng(path, renderExact(transport, layer), display);
}

}  // namespace

int runSelect(const std::vector<std::string>& argv) {
    Args args("select", argv,
              withDisplayOptions({{"--env", 1},
                                  {"--strokes", 1},
                                  {"--kind", 1},
                                  {"--channels", 1},
                                  {"--eps-scale", 1},
                                  {"--out", 1},
                                  {"--edit-res", 1},
                                  {"--layout", 1},
                                  {"--cache", 1}}),
              {"--fill-in"});
    if (args.helpRequested()) {
        std::fputs(kUsage, stdout);
        std::fputs(displayOptionHelp(), stdout);
        return 0;
    }
    args.requirePositional({"SCENE"});
    if (!args.has("--env")) throw Error("select", "--env MAP is required (an EXR or .hdr environment map)");
    if (!args.has("--strokes"))
        throw Error("select", "--strokes STROKES.json is required (see docs/selection-and-edits.md)");
    SelectOptions options;
    options.kind = parseFeatureKind(args.get("--kind", "auto"), "select: --kind");
    options.channels = parseChannelMode(args.get("--channels", "rgb"), "select: --channels");
    options.fillIn = args.has("--fill-in");
    options.epsScale = args.getFloat("--eps-scale", 1.0f);
    if (!(options.epsScale >= 0))
        throw Error("select: --eps-scale", "must be zero or positive, got " + args.get("--eps-scale"));
    const int editRes = args.getInt("--edit-res", 128);
    if (editRes < 1 || editRes > 2048) throw Error("select: --edit-res", "must be between 1 and 2048");
    const std::string layoutName = args.get("--layout", "latlong");
    if (layoutName != "latlong" && layoutName != "cube")
        throw Error("select: --layout", "must be 'latlong' or 'cube', got '" + layoutName + "'");
    const EnvmapLayout layout = layoutName == "cube" ? EnvmapLayout::Cube : EnvmapLayout::LatLong;
    const DisplayTransform display(displaySettingsFrom(args));  // fail early on bad display options
    const std::string outDir = args.get("--out", "out/select");

    // Everything a user can get wrong is read before the (possibly long) precompute.
    const StrokeSet strokes = loadStrokes(args.get("--strokes"));
    const Scene scene = loadScene(args.positional()[0]);
    options.meanAlbedo = scene.meanAlbedo();
    const CubeMap env = loadEnvMap(args.get("--env"), editRes);
    {
        std::error_code ec;
        std::filesystem::create_directories(outDir, ec);
        if (ec) throw Error(outDir, "cannot create the output directory (" + ec.message() + ")");
    }
    bool built = false;
    std::string warning;
    auto transport = TransportCache::openOrBuild(scene, args.get("--cache"), terminalProgress("precompute"),
                                                 &built, &warning);
    if (!warning.empty()) std::fprintf(stderr, "envylight: warning: %s\n", warning.c_str());

    const auto start = Clock::now();
    const Selection sel = selectFeature(env, *transport, strokes, options, {}, &scene.camera);
    const double ms = msSince(start);

    const Layers& l = sel.layers;
    const SelectionContext& ctx = *l.context;
    double selectedOmega = 0;
    for (size_t k = 0; k < sel.mask.texelCount(); ++k)
        if (sel.mask[k] != Rgb(0)) selectedOmega += env.solidAngle(k);
    const Rgb fgEnergy = l.foreground.integral(), total = env.integral();
    std::printf(
        "selected %zu of %zu texels (%.2f%% of the sphere; per channel %zu %zu %zu), %s, %s channels%s\n",
        sel.selectedTexels, env.texelCount(), 100.0 * selectedOmega / (4 * kPiD), sel.selectedPerChannel[0],
        sel.selectedPerChannel[1], sel.selectedPerChannel[2], toString(ctx.kind), toString(ctx.channels),
        options.fillIn ? ", filled in" : "");
    std::printf(
        "foreground holds %.1f%% of the light; epsilon %.4g (= %.3g x 0.2 x mean %.4g x albedo %.3f)\n",
        100.0 * luminance(fgEnergy) / std::max(1e-30f, luminance(total)), ctx.epsilon, ctx.epsScale,
        ctx.meanIntensity, ctx.meanAlbedo);
    std::printf("strokes: %zu in pixels, %zu out pixels; selection took %.1f ms (transport %s)\n",
                ctx.in.strokePixels, ctx.out.strokePixels, ms, built ? "computed now" : "from the cache");
    // t̄ averages only what the strokes see of the scene (core/edit/stroke_transport.h).
    for (const auto& [t, group] : {std::pair{&ctx.in, "in"}, std::pair{&ctx.out, "out"}})
        if (const std::string note = droppedPixelsNote(*t, group); !note.empty())
            std::fprintf(stderr, "envylight: warning: %s\n", note.c_str());

    const std::string dir = outDir + "/";
    writeEnvMap(dir + "fg.exr", l.foreground, layout);
    writeEnvMap(dir + "bg.exr", l.background, layout);
    writeEnvMap(dir + "mask.exr", sel.mask, layout);
    writeEnvMap(dir + "delta.exr", sel.delta, layout);
    writeRender(dir + "render_fg.png", *transport, l.foreground, display);
    writeRender(dir + "render_bg.png", *transport, l.background, display);
    writeRender(dir + "render_sum.png", *transport, l.sum(), display);
    writePng(dir + "delta.png", hemispheres(deltaView(sel.delta), 256), display);
    std::printf("wrote %s{fg,bg,mask,delta}.exr and render_{fg,bg,sum}.png, delta.png\n", dir.c_str());
    return 0;
}

}  // namespace envy::cli
