// envy.FillIn: §3.1 "Fill-in": fills the background's holes inside the selection with the
// 1/sin-weighted average of their boundary, Lb = min(L, L̂), and gives the foreground the rest.
#include "core/edit/fill_in.h"
#include "nodes/registry.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Layers").doc("Fills the holes a selection left in the background (§3.1, optional in the paper).");
    b.input("layers", PortType::Layers)
        .describe("layers straight from Select or Read Layers, not edited (their mask says where the holes are)");
    b.output("layers", PortType::Layers);
}

void evaluate(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    if (!in->selectionMask())
        throw Error("the layers carry no selection mask: connect them from a Select or a Read Layers (not through a Swap)");
    // Why FillIn refuses edited layers rather than fill from the selection's original map:
    // §3.1 defines the fill on the map the selection split, Lb = min(L, L̂) with L̂ from L's
    // values around the hole. After an edit, Lf + Lb is another map: filling it breaks that
    // (after Contrast α = 0 the hole is black and stays black; after a rotation the mask no
    // longer lies where the light went), while re-splitting the original L would silently
    // throw the edits away. A compositor expects a node to work or to say why, and FillIn
    // belongs right after the split, where it always works.
    if (in->edited())
        throw Error("the layers were edited after their selection: fill-in (§3.1) fills the holes a Select left in the "
                    "background of the map it split, Lb = min(L, L̂), and after an edit Lf + Lb is no longer that map "
                    "(filling it would leave a Contrast α = 0 hole black; filling the original would undo the edit). "
                    "Connect Fill In directly after the Select or Read Layers, and the edits after it");
    ctx.setOutput("layers", LayersValue::make(fillIn(in->toLayers(), *in->selectionMask(), ctx.progress("fill-in")), in->selectionMask()));
}

}  // namespace

void registerFillIn(NodeRegistry& reg) { reg.add("envy.FillIn", "Fill In", declare, evaluate); }

}  // namespace envy::nodes
