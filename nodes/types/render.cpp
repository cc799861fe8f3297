// envy.Render: the real-time preview of §4 — the scene relit by the map through the
// wavelet-compressed transport (Ng et al. 2003), showing the sum or one layer (§3.1's
// foreground/background renders).
#include "core/prt/relight.h"
#include "nodes/registry.h"
#include "nodes/types/common.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Output").doc("Renders the scene lit by the map or the layers (PRT preview, §4).");
    b.input("scene", PortType::Scene);
    b.input("layers", PortType::Layers).makeOptional().describe("layers to render (or connect envmap)");
    b.input("envmap", PortType::EnvMap).makeOptional().describe("a map to render (or connect layers)");
    b.output("image", PortType::Image);
    b.addEnum("show", {"sum", "foreground", "background"}, "sum").describe("with layers: L = Lf + Lb, Lf or Lb");
    b.addInt("terms", 500, 6, 24576).describe("wavelet terms kept per pixel (§4: 500; 1000 for complex shadows)");
}

void evaluate(EvalContext& ctx) {
    const bool layers = ctx.isConnected("layers"), envmap = ctx.isConnected("envmap");
    if (layers == envmap) throw Error(layers ? "connect layers or envmap, not both" : "connect layers or envmap");
    auto scene = ctx.input<SceneValue>("scene");
    CompressionSettings settings;
    settings.terms = ctx.getInt("terms");
    auto transport = sceneCompressedTransport(*scene, settings, ctx);
    ctx.checkCancelled();
    const std::string& show = ctx.getEnum("show");
    if (envmap) {
        if (show != "sum") throw Error("show '" + show + "' needs layers; an envmap renders as 'sum'");
        ctx.setOutput("image", std::make_shared<ImageValue>(relight(*transport, ctx.input<EnvMapValue>("envmap")->map()), ImageLayer::Sum));
        return;
    }
    auto in = ctx.input<LayersValue>("layers");
    const ImageLayer which = show == "foreground" ? ImageLayer::Foreground : show == "background" ? ImageLayer::Background : ImageLayer::Sum;
    // Rendering is linear in the light, so the sum is the render of Lf + Lb.
    const CubeMap& map = which == ImageLayer::Foreground ? in->foreground()
                         : which == ImageLayer::Background ? in->background()
                                                           : in->foreground() + in->background();
    ctx.setOutput("image", std::make_shared<ImageValue>(relight(*transport, map), which));
}

}  // namespace

void registerRender(NodeRegistry& reg) { reg.add("envy.Render", "Render", declare, evaluate); }

}  // namespace envy::nodes
