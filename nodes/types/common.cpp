#include "nodes/types/common.h"

#include <chrono>
#include <mutex>

#include <nlohmann/json.hpp>

#include "core/edit/stroke_transport.h"
#include "core/edit/strokes.h"
#include "core/prt/prt_cache.h"
#include "core/transport/progressive_render.h"
#include "core/transport/render_exact.h"
#include "core/transport/transport_cache.h"
#include "nodes/evaluator.h"
#include "nodes/resources.h"

namespace envy::nodes {

void addLayerParam(NodeDeclBuilder& b, const char* what) {
    b.addEnum("layer", {"foreground", "background"}, "foreground").describe(what);
}

PortSpec& addStrokeSceneInput(NodeDeclBuilder& b) {
    return b.input("scene", PortType::Scene)
        .pulledAtFrameOf("frame")
        .describe("whose rendered image the strokes are drawn on, read at the strokes' frame");
}

std::shared_ptr<const SceneValue> strokeScene(EvalContext& ctx) {
    const int frame = ctx.inputFrame("scene");
    if (frame == ctx.frame()) return ctx.input<SceneValue>("scene");
    try {
        return ctx.input<SceneValue>("scene");
    } catch (const NodeError& e) {
        throw Error("the scene at frame " + std::to_string(frame) + ", the frame the strokes were drawn on (parameter 'frame'" +
                    (ctx.getInt("frame") == 0 ? ": 0, the graph's first frame" : std::string()) + "), cannot be made: " + e.what());
    }
}

void addStrokeFrameParam(NodeDeclBuilder& b) {
    b.addInt("frame", 0, -1000000, 1000000)
        .describe("the frame the strokes were drawn on, whose scene they read (0: the graph's first frame); "
                  "the result is the same at every frame");
}

LayerTarget layerParam(const EvalContext& ctx) { return parseLayerTarget(ctx.getEnum("layer"), "layer"); }

namespace {
constexpr int kPartialEveryMs = 300;
// Keys of a scene's store (SceneValue::resources()); the store belongs to one scene.
constexpr uint64_t kTransportSlot = 1;
constexpr uint64_t kTracerSlot = 2;
uint64_t compressedSlot(const CompressionSettings& s) { return Hasher(3).pod(s.hash()).digest(); }
uint64_t backgroundSlot(int envFaceRes) { return Hasher(4).pod(envFaceRes).digest(); }

/// A ray tracer with the scene it references kept alive.
struct TracerHolder {
    std::shared_ptr<const Scene> scene;
    RayTracer tracer;
    explicit TracerHolder(std::shared_ptr<const Scene> s) : scene(std::move(s)), tracer(*scene) {}
};
}  // namespace

std::shared_ptr<const TransportSource> sceneTransport(const SceneValue& scene, EvalContext& ctx, const CubeMap* previewLight) {
    return scene.resources().acquire<TransportSource>(kTransportSlot, [&]() -> std::shared_ptr<const TransportSource> {
        std::string warning;
        // While it is precomputed, the scene lit by previewLight, exactly, for what is done
        // (coarse to fine), handed to the GUI every kPartialEveryMs.
        PrecomputeOptions options;
        std::unique_ptr<ProgressiveRender> partial;
        std::mutex emitMu;
        auto last = std::chrono::steady_clock::now();
        if (previewLight) {
            const Scene& sc = scene.scene();
            partial = std::make_unique<ProgressiveRender>(sc.camera.width, sc.camera.height,
                                                          lightForTransport(*previewLight, sc.transport.lightFaceRes));
            options.observer = [&](std::span<const uint32_t> pixels, std::span<const Rgb> rows) {
                partial->add(pixels, rows);
                std::unique_lock lock(emitMu, std::try_to_lock);  // one thread emits; the others go on
                if (!lock.owns_lock()) return;
                const auto now = std::chrono::steady_clock::now();
                if (now - last < std::chrono::milliseconds(kPartialEveryMs)) return;
                last = now;
                ctx.partialImage(std::make_shared<const ImageRgb>(partial->image()));
            };
        }
        auto cache = TransportCache::openOrBuild(scene.scene(), scene.cacheDir(), ctx.progress("transport precompute"), nullptr,
                                                 &warning, options);
        if (!warning.empty()) ctx.warn(warning);
        return cache;
    });
}

std::shared_ptr<const TransportSource> sceneTransportIfOpen(const SceneValue& scene) {
    return scene.resources().find<TransportSource>(kTransportSlot);
}

std::shared_ptr<const RayTracer> sceneTracer(const SceneValue& scene) {
    auto holder = scene.resources().acquire<TracerHolder>(
        kTracerSlot, [&] { return std::make_shared<const TracerHolder>(scene.scenePtr()); });
    return std::shared_ptr<const RayTracer>(holder, &holder->tracer);
}

std::shared_ptr<const StrokeTransport> strokeTransport(const SceneValue& scene, const TransportSource& transport,
                                                       const StrokeSet& strokes, const char* group, int editFaceRes,
                                                       EvalContext& ctx) {
    const std::vector<uint32_t> pixels = rasterizeGroup(strokes, group, transport.width(), transport.height());
    // The transport key covers the scene's content, its camera included.
    const uint64_t key = Hasher(6)
                             .pod(transport.key())
                             .pod(editFaceRes)
                             .bytes(pixels.data(), pixels.size() * sizeof(uint32_t))
                             .digest();
    auto t = ctx.resources().acquire<StrokeTransport>(key, [&] {
        return std::make_shared<const StrokeTransport>(averageTransport(transport, pixels, editFaceRes, ctx.progress("stroke transport"),
                                                                        &scene.scene().camera, groupWhere(strokes, group)));
    });
    if (const std::string note = droppedPixelsNote(*t, group); !note.empty()) ctx.warn(note);
    return t;
}

std::shared_ptr<const SharpBackground> sceneBackground(const SceneValue& scene, int envFaceRes, EvalContext& ctx) {
    auto source = sceneTransport(scene, ctx);
    return scene.resources().acquire<SharpBackground>(backgroundSlot(envFaceRes), [&] {
        return std::make_shared<const SharpBackground>(*source, scene.scene().camera, envFaceRes);
    });
}

std::shared_ptr<const CompressedTransport> sceneCompressedTransport(const SceneValue& scene,
                                                                    const CompressionSettings& settings, EvalContext& ctx,
                                                                    const CubeMap* previewLight) {
    auto source = sceneTransport(scene, ctx, previewLight);
    return scene.resources().acquire<CompressedTransport>(compressedSlot(settings), [&] {
        std::string warning;
        const std::string dir = scene.cacheDir().empty() ? TransportCache::defaultCacheDir() : scene.cacheDir();
        auto c = std::make_shared<const CompressedTransport>(openOrBuild(*source, settings, dir, ctx.progress("wavelet compression"), nullptr, &warning));
        if (!warning.empty()) ctx.warn(warning);
        return c;
    });
}

StrokeSet strokesParam(const EvalContext& ctx, const char* name) {
    return strokesFromJson(ctx.getStrokes(name), std::string("parameter '") + name + "'");
}

std::string checkStrokesJson(const nlohmann::json& j) {
    try {
        strokesFromJson(j, "strokes");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace envy::nodes
