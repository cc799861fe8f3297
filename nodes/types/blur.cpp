// envy.Blur: §3.2 "Blur": the layer convolved with a normalised spherical gaussian of size
// 1/k, L̃(ω) = ∫L(ω')e^{k(ω·ω')}dω' / ∫e^{k(ω·ω')}dω' (energy kept). The size is keyframeable (§3.3).
#include "core/edit/blur.h"
#include "nodes/registry.h"
#include "nodes/types/common.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Edit").doc("Softens the feature's edges: spherical-gaussian blur of one layer (§3.2).");
    b.input("layers", PortType::Layers);
    b.output("layers", PortType::Layers);
    b.addFloat("size", 0.0, 0.0, 100.0).describe("1/k; the kernel's angular radius is about √(1/k) radians; 0 leaves the layer as is");
    addLayerParam(b, "the layer blurred");
}

void evaluate(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    const double size = ctx.getFloat("size");
    if (size <= 0.0) {
        ctx.setOutput("layers", in);
        return;
    }
    const LayerTarget target = layerParam(ctx);
    auto blurred = std::make_shared<const CubeMap>(blurMap(in->linear(target)->map(), 1.0 / size, ctx.progress("blur")));
    ctx.setOutput("layers", in->withLayer(target, blurred));
}

}  // namespace

void registerBlur(NodeRegistry& reg) { reg.add("envy.Blur", "Blur", declare, evaluate); }

}  // namespace envy::nodes
