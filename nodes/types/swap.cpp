// envy.Swap: exchanges the layers, so the edits downstream act on what was the background
// (the feature's complement). The layers are shared, not copied.
#include "nodes/registry.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Layers").doc("Exchanges foreground and background; the selection context is kept, the mask dropped "
                             "(the new background has no holes where it was).");
    b.input("layers", PortType::Layers);
    b.output("layers", PortType::Layers).describe("the background as foreground and vice versa");
}

void evaluate(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    ctx.setOutput("layers", std::make_shared<LayersValue>(in->backgroundLinear(), in->foregroundLinear(), in->context(), nullptr));
}

}  // namespace

void registerSwap(NodeRegistry& reg) { reg.add("envy.Swap", "Swap", declare, evaluate); }

}  // namespace envy::nodes
