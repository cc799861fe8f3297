// envy.FillIn: §3.1 "Fill-in": fills the background's holes inside the selection with the
// 1/sin-weighted average of their boundary, Lb = min(L, L̂), and gives the foreground the rest.
#include "core/edit/fill_in.h"
#include "nodes/registry.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Layers").doc("Fills the holes a selection left in the background (§3.1, optional in the paper).");
    b.input("layers", PortType::Layers).describe("layers from Select (their mask says where the holes are)");
    b.output("layers", PortType::Layers);
}

void evaluate(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    if (!in->selectionMask())
        throw Error("the layers carry no selection mask: connect them from a Select (through edits of the foreground, "
                    "not through a Swap)");
    ctx.setOutput("layers", LayersValue::make(fillIn(in->toLayers(), *in->selectionMask(), ctx.progress("fill-in")), in->selectionMask()));
}

}  // namespace

void registerFillIn(NodeRegistry& reg) { reg.add("envy.FillIn", "Fill In", declare, evaluate); }

}  // namespace envy::nodes
