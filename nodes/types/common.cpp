#include "nodes/types/common.h"

#include <nlohmann/json.hpp>

#include "core/edit/stroke_transport.h"
#include "core/edit/strokes.h"
#include "core/prt/prt_cache.h"
#include "core/transport/transport_cache.h"
#include "nodes/resources.h"

namespace envy::nodes {

void addLayerParam(NodeDeclBuilder& b, const char* what) {
    b.addEnum("layer", {"foreground", "background"}, "foreground").describe(what);
}

LayerTarget layerParam(const EvalContext& ctx) { return parseLayerTarget(ctx.getEnum("layer"), "layer"); }

namespace {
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

std::shared_ptr<const TransportSource> sceneTransport(const SceneValue& scene, EvalContext& ctx) {
    return scene.resources().acquire<TransportSource>(kTransportSlot, [&]() -> std::shared_ptr<const TransportSource> {
        std::string warning;
        auto cache = TransportCache::openOrBuild(scene.scene(), scene.cacheDir(), ctx.progress(), nullptr, &warning);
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

std::shared_ptr<const StrokeTransport> strokeTransport(const TransportSource& transport, std::vector<uint32_t> pixels,
                                                       int editFaceRes, EvalContext& ctx) {
    const uint64_t key = Hasher(5)
                             .pod(transport.key())
                             .pod(editFaceRes)
                             .bytes(pixels.data(), pixels.size() * sizeof(uint32_t))
                             .digest();
    return ctx.resources().acquire<StrokeTransport>(key, [&] {
        return std::make_shared<const StrokeTransport>(averageTransport(transport, pixels, editFaceRes, ctx.progress()));
    });
}

std::shared_ptr<const SharpBackground> sceneBackground(const SceneValue& scene, int envFaceRes, EvalContext& ctx) {
    auto source = sceneTransport(scene, ctx);
    return scene.resources().acquire<SharpBackground>(backgroundSlot(envFaceRes), [&] {
        return std::make_shared<const SharpBackground>(*source, scene.scene().camera, envFaceRes);
    });
}

std::shared_ptr<const CompressedTransport> sceneCompressedTransport(const SceneValue& scene,
                                                                    const CompressionSettings& settings, EvalContext& ctx) {
    auto source = sceneTransport(scene, ctx);
    return scene.resources().acquire<CompressedTransport>(compressedSlot(settings), [&] {
        std::string warning;
        const std::string dir = scene.cacheDir().empty() ? TransportCache::defaultCacheDir() : scene.cacheDir();
        auto c = std::make_shared<const CompressedTransport>(openOrBuild(*source, settings, dir, ctx.progress(), nullptr, &warning));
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
