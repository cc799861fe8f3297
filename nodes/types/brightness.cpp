// envy.Brightness: §3.2 "Brightness and Tint", L̃f(ω) = α·Lf(ω) with α a colour (here
// scale · tint, so brightness and hue can be keyframed separately, §3.3).
#include "nodes/registry.h"
#include "nodes/types/common.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Edit").doc("Scales one layer by a colour: brightness and tint of the selected feature (§3.2).");
    b.input("layers", PortType::Layers);
    b.output("layers", PortType::Layers);
    b.addFloat("scale", 1.0, 0.0, 1e6).describe("α: the brightness factor (0 removes the feature)");
    b.addColor("tint", glm::dvec3(1.0), 0.0, 1e6).describe("per-channel factor, multiplied with scale");
    addLayerParam(b, "the layer scaled");
}

void evaluate(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    const Rgb alpha = float(ctx.getFloat("scale")) * ctx.getColor("tint");
    const LayerTarget target = layerParam(ctx);
    // Only the target layer's weight changes (LinearMap): no texel is touched, and
    // envy.Render re-composes the renders it made of the layer's maps.
    ctx.setOutput("layers", in->withLayer(target, LinearMap::scaled(*in->linear(target), alpha)));
}

}  // namespace

void registerBrightness(NodeRegistry& reg) { reg.add("envy.Brightness", "Brightness", declare, evaluate); }

}  // namespace envy::nodes
