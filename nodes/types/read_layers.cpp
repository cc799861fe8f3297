// envy.ReadLayers: the way back of the paper's integrated workflow (§3 "Workflow", §6): reads a
// set WriteLayers wrote — Lf and Lb as an external editor left them, the mask, and the
// selection context, so Contrast and FillIn work downstream as after the original Select.
#include <string>
#include <vector>

#include "core/edit/layers_io.h"
#include "nodes/registry.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Input").doc("Reads layers written by WriteLayers, edited or not, with their selection (§6).");
    b.output("layers", PortType::Layers)
        .describe("Lf and Lb at the edit resolution, with the selection and mask written");
    // An edited Lf must change the cache key: the files the sidecar names are stamped too.
    b.addPath("file", PathRole::Input)
        .describe("the sidecar <base>.layers.json WriteLayers wrote, relative to the graph file; "
                  "'####' is the frame number")
        .referencedFiles = [](const std::string& sidecar) { return layersReferencedFiles(sidecar); };
}

void evaluate(EvalContext& ctx) {
    const std::string& file = ctx.getPath("file");
    if (file.empty()) throw Error("parameter 'file' names no file");
    LayersFromFiles r = readLayers(file);
    for (const std::string& w : r.warnings) ctx.warn(w);
    auto mask = r.mask.empty() ? nullptr : std::make_shared<const CubeMap>(std::move(r.mask));
    ctx.setOutput("layers", std::make_shared<LayersValue>(
                                std::make_shared<const CubeMap>(std::move(r.layers.foreground)),
                                std::make_shared<const CubeMap>(std::move(r.layers.background)),
                                std::move(r.layers.context), std::move(mask)));
}

}  // namespace

void registerReadLayers(NodeRegistry& reg) { reg.add("envy.ReadLayers", "Read Layers", declare, evaluate); }

}  // namespace envy::nodes
