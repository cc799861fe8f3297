// envy.Scene: a scene file (docs/scene-format.md) and, shared by every node downstream, its
// transport — precomputed once per scene content and kept on disk (core/transport), opened
// by the first node that needs it.
#include "core/scene/scene_loader.h"
#include "nodes/registry.h"
#include "nodes/resources.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Input").doc("Loads a scene (meshes, materials, camera, transport settings).");
    b.output("scene", PortType::Scene);
    b.addPath("file", PathRole::Input).describe("envylight-scene JSON file, relative to the graph file");
    b.addPath("cache_dir", PathRole::Output).describe("folder of transport caches; empty: $ENVY_CACHE_DIR or ~/.cache/envylight");
}

void evaluate(EvalContext& ctx) {
    const std::string& file = ctx.getPath("file");
    if (file.empty()) throw Error("parameter 'file' names no scene file");
    auto scene = std::make_shared<const Scene>(loadScene(file));
    const uint64_t hash = scene->contentHash();
    // One store per scene content: two Scene nodes reading the same scene (or the same file
    // re-read after an unrelated edit) share its transport.
    auto store = ctx.resources().acquire<SharedResources>(Hasher().str("envy.Scene").pod(hash).digest(), [] {
        return std::make_shared<const SharedResources>(SharedResources::Holding::Strong);
    });
    ctx.setOutput("scene", std::make_shared<SceneValue>(scene, hash, store, ctx.getPath("cache_dir")));
}

}  // namespace

void registerScene(NodeRegistry& reg) { reg.add("envy.Scene", "Scene", declare, evaluate); }

}  // namespace envy::nodes
