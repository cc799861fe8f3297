// envy.Contrast: §3.2 "Contrast": L̃f = α·Lf and L̃b = β·Lb with
// β = 1 + (1 − α)·∫Lf t̄out / ∫Lb t̄out, so the out stroke's rendered colour does not change.
#include "core/edit/edits.h"
#include "nodes/registry.h"
#include "nodes/types/common.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Edit").doc("Brightens or darkens the feature while its surroundings (the out stroke) stay as they are (§3.2).");
    b.input("layers", PortType::Layers).describe("layers from Select (the out stroke's transport comes with them)");
    b.output("layers", PortType::Layers);
    b.addFloat("alpha", 1.0, 0.0, 1e4).describe("α: the feature's scale; 0 removes it, > 1 raises contrast");
    addLayerParam(b, "the layer scaled by α (the other gets β)");
}

void evaluate(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    if (!in->context()) throw Error("the layers carry no selection (contrast needs the out stroke): connect them from a Select");
    const LayerTarget target = layerParam(ctx);
    const LayerTarget other = target == LayerTarget::Foreground ? LayerTarget::Background : LayerTarget::Foreground;
    const ContrastFactors f =
        contrastFactors(in->linear(target)->map(), in->linear(other)->map(), *in->context(), Rgb(float(ctx.getFloat("alpha"))));
    if (f.clamped) ctx.warn(f.note);
    // Both layers only change weight (LinearMap): envy.Render re-composes, no transport multiply.
    auto scaled = in->withLayer(target, LinearMap::scaled(*in->linear(target), f.alpha));
    ctx.setOutput("layers", scaled->withLayer(other, LinearMap::scaled(*in->linear(other), f.beta)));
}

}  // namespace

void registerContrast(NodeRegistry& reg) { reg.add("envy.Contrast", "Contrast", declare, evaluate); }

}  // namespace envy::nodes
