// envy.WriteLayers: the paper's integrated workflow (§3 "Workflow", §6): writes the foreground
// and background as ordinary EXR environment maps an image editor opens, with the mask and
// the selection beside them (core/edit/layers_io.h), one set per frame when the name holds
// '####'. envy.ReadLayers brings the edited files back.
#include <filesystem>

#include "core/edit/layers_io.h"
#include "nodes/registry.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Output")
        .doc(
            "Writes Lf, Lb, the mask and the selection for an external editor (§6); runs every time it is "
            "evaluated.")
        .notCached();
    b.input("layers", PortType::Layers);
    b.addPath("file", PathRole::Output)
        .describe(
            "base name (out/shot.#### writes out/shot.0001.fg.exr, …), folder (out/layers/) or sidecar "
            "(x.layers.json), relative to the graph file; '####' is the frame number")
        .exclusiveOutput = true;
    b.addEnum("layout", {"latlong", "cube"}, "latlong")
        .describe("OpenEXR envmap layout of Lf, Lb and the mask (cube reads back bit for bit)");
    b.addInt("height", 0, 0, 16384)
        .describe("lat-long rows (width is twice that); 0 picks 2·face resolution");
    b.addBool("mask", true).describe("also write the selection mask, when the layers carry one");
}

void evaluate(EvalContext& ctx) {
    const std::string& file = ctx.getPath("file");
    if (file.empty()) throw Error("parameter 'file' names no file");
    auto in = ctx.input<LayersValue>("layers");
    const std::string base = layersBaseName(file);
    // Frame sequences usually go to a folder of their own; make it rather than fail (as Write).
    const std::filesystem::path parent = std::filesystem::path(base).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    LayersWriteOptions o;
    o.layout = ctx.getEnum("layout") == "cube" ? EnvmapLayout::Cube : EnvmapLayout::LatLong;
    o.latLongHeight = o.layout == EnvmapLayout::LatLong ? ctx.getInt("height") : 0;
    const CubeMap* mask = ctx.getBool("mask") && in->selectionMask() ? in->selectionMask().get() : nullptr;
    writeLayers(base, in->foreground(), in->background(), in->context().get(), mask, o);
}

}  // namespace

void registerWriteLayers(NodeRegistry& reg) {
    reg.add("envy.WriteLayers", "Write Layers", declare, evaluate);
}

}  // namespace envy::nodes
