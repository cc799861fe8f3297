// envy.Sharpen: §3.2 "Sharpen": each connected component of the layer shrinks toward its
// centre ω_c by the ratio s (energy kept per component); ω_c is the brightest direction
// unless a direction is given. The ratio is keyframeable (§3.3).
#include "core/edit/warp.h"
#include "nodes/registry.h"
#include "nodes/types/common.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Edit").doc("Sharpens the feature's edges by shrinking its layer toward a centre (§3.2).");
    b.input("layers", PortType::Layers);
    b.output("layers", PortType::Layers);
    b.addFloat("ratio", 1.0, 0.01, 10.0).describe("s: the size of the result over the original's (< 1 sharpens, 1 is the identity)");
    b.addEnum("centre", {"brightest", "direction"}, "brightest").describe("ω_c: each component's brightest texel, or 'direction'");
    b.addDirection("direction", glm::dvec3(0, 1, 0)).describe("ω_c when centre is 'direction'");
    addLayerParam(b, "the layer sharpened");
}

void evaluate(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    if (ctx.getFloat("ratio") == 1.0) {
        ctx.setOutput("layers", in);  // the identity, exactly (no energy rescale)
        return;
    }
    std::optional<Vec3> centre;
    if (ctx.getEnum("centre") == "direction") centre = ctx.getDirection("direction");
    const LayerTarget target = layerParam(ctx);
    auto sharp = std::make_shared<const CubeMap>(sharpenMap(in->linear(target)->map(), ctx.getFloat("ratio"), centre));
    ctx.setOutput("layers", in->withLayer(target, sharp));
}

}  // namespace

void registerSharpen(NodeRegistry& reg) { reg.add("envy.Sharpen", "Sharpen", declare, evaluate); }

}  // namespace envy::nodes
