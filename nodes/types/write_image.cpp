// envy.WriteImage: writes a rendered image (§4's preview) as EXR (scene-linear radiance) or PNG
// (display-encoded through OpenColorIO: exposure → look → the display's view), one file per
// frame when the name holds '####'. The format follows the file's extension.
#include <algorithm>
#include <filesystem>
#include <optional>

#include "core/image/exr_io.h"
#include "core/image/ocio_display.h"
#include "core/image/png_io.h"
#include "nodes/registry.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

std::string lowerExtension(const std::string& file) {
    std::string ext = std::filesystem::path(file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

void declare(NodeDeclBuilder& b) {
    b.category("Output").doc("Writes an image: .exr linear, .png through an OCIO display; runs every time.").notCached();
    b.input("image", PortType::Image);
    ParamSpec& file = b.addPath("file", PathRole::Output)
        .describe("output .exr (linear) or .png (display-encoded), relative to the graph file; '####' is the frame");
    file.extensions = {".exr", ".png"};
    file.exclusiveOutput = true;
    b.addPath("ocio_config", PathRole::Input).describe("OCIO config for PNGs; empty: $OCIO, else the project's");
    b.addString("display").describe("OCIO display; empty: the config's default");
    b.addString("view").describe("OCIO view; empty: the display's default");
    b.addString("look").describe("OCIO look(s) applied before the view; empty: none");
    b.addFloat("exposure", 0.0, -30.0, 30.0).describe("stops: linear values are multiplied by 2^exposure (PNG only)");
}

void evaluate(EvalContext& ctx) {
    const std::string& file = ctx.getPath("file");
    if (file.empty()) throw Error("parameter 'file' names no file");
    const std::string ext = lowerExtension(file);
    if (ext != ".exr" && ext != ".png")
        throw Error("parameter 'file': '" + file + "' must end in .exr (linear) or .png (display-encoded)");
    // Build the display transform before pulling the (expensive) image, so a misspelt view
    // fails at once.
    std::optional<DisplayTransform> display;
    if (ext == ".png") {
        DisplaySettings s;
        s.config = ctx.getPath("ocio_config");
        s.display = ctx.getString("display");
        s.view = ctx.getString("view");
        s.look = ctx.getString("look");
        s.exposure = float(ctx.getFloat("exposure"));
        display.emplace(s);
    }
    auto in = ctx.input<ImageValue>("image");
    const std::filesystem::path parent = std::filesystem::path(file).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (display)
        writePng(file, in->image(), *display);
    else
        writeExr(file, in->image(), EnvmapLayout::None, ExrPixelType::Float);
}

}  // namespace

void registerWriteImage(NodeRegistry& reg) { reg.add("envy.WriteImage", "Write Image", declare, evaluate); }

}  // namespace envy::nodes
