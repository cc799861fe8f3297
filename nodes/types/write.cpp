// envy.Write: writes an environment map as EXR with the `envmap` attribute (lat-long or cube),
// one file per frame when the name holds '####' (§3.3: "a new environment map for each frame").
#include <filesystem>

#include "core/envmap/envmap_io.h"
#include "nodes/registry.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Output").doc("Writes the map to an EXR file; runs every time it is evaluated.").notCached();
    b.input("envmap", PortType::EnvMap);
    ParamSpec& file = b.addPath("file", PathRole::Output)
                          .describe("output EXR, relative to the graph file; '####' is the frame number");
    file.extensions = {".exr"};
    file.exclusiveOutput = true;
    b.addEnum("layout", {"latlong", "cube"}, "latlong").describe("OpenEXR envmap layout written");
    b.addInt("height", 0, 0, 16384).describe("lat-long rows (width is twice that); 0 picks 2·face resolution");
}

void evaluate(EvalContext& ctx) {
    const std::string& file = ctx.getPath("file");
    if (file.empty()) throw Error("parameter 'file' names no file");
    auto in = ctx.input<EnvMapValue>("envmap");
    // Frame sequences usually go to a folder of their own; make it rather than fail.
    const std::filesystem::path parent = std::filesystem::path(file).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    const EnvmapLayout layout = ctx.getEnum("layout") == "cube" ? EnvmapLayout::Cube : EnvmapLayout::LatLong;
    const EnvMapWritten written =
        writeEnvMap(file, in->map(), layout, layout == EnvmapLayout::LatLong ? ctx.getInt("height") : 0);
    // Not a loss (float keeps every value), but the file is twice the size a user may expect.
    if (!written.note().empty()) ctx.warn(written.note());
}

}  // namespace

void registerWrite(NodeRegistry& reg) { reg.add("envy.Write", "Write", declare, evaluate); }

}  // namespace envy::nodes
