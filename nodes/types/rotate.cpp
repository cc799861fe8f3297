// envy.Rotate: §3.2 "Translation": a lighting feature moves when its layer is rotated,
// L̃f(ω) = Lf(R⁻¹ω), energy kept (core/edit/warp.h). The rotation is keyframeable and
// interpolated by slerp (§3.3).
#include "core/edit/warp.h"
#include "nodes/registry.h"
#include "nodes/types/common.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Edit").doc("Rotates one layer: moves the selected feature over the sphere (§3.2, translation).");
    b.input("layers", PortType::Layers);
    b.output("layers", PortType::Layers);
    b.addRotation("rotation").describe("R: a light at direction d moves to R·d");
    addLayerParam(b, "the layer rotated");
}

void evaluate(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    const LayerTarget target = layerParam(ctx);
    auto turned = std::make_shared<const CubeMap>(rotateMap(in->linear(target)->map(), ctx.getRotationMatrix("rotation")));
    // The background's holes stay where they were, so the mask is still theirs.
    ctx.setOutput("layers", in->withLayer(target, turned));
}

}  // namespace

void registerRotate(NodeRegistry& reg) { reg.add("envy.Rotate", "Rotate", declare, evaluate); }

}  // namespace envy::nodes
