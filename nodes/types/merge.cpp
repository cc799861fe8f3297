// envy.Merge: Lf + Lb → L. Selection splits L exactly (§3.1, L = Lf + Lb), so merging
// unedited layers gives the original map back, texel for texel.
#include "nodes/registry.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Layers").doc("Sums the foreground and background layers into one environment map.");
    b.input("layers", PortType::Layers).describe("the split to merge");
    b.output("envmap", PortType::EnvMap).describe("Lf + Lb");
}

void evaluate(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    // Kept as the weighted sum of the layers' maps (LinearMap): summed when a consumer
    // reads the texels, re-composed from per-map renders by envy.Render.
    ctx.setOutput("envmap", std::make_shared<EnvMapValue>(LinearMap::sum(*in->foregroundLinear(), *in->backgroundLinear())));
}

}  // namespace

void registerMerge(NodeRegistry& reg) { reg.add("envy.Merge", "Merge", declare, evaluate); }

}  // namespace envy::nodes
