// envy.EnvMap: an environment map from a file (EXR lat-long or cube, Radiance .hdr), as a cube
// map at the edit resolution (§4: 128² per face), turned and exposed.
#include <cmath>

#include "core/edit/warp.h"
#include "core/envmap/envmap_io.h"
#include "nodes/registry.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Input").doc("Reads an environment map; '####' in the file name is the frame number.");
    b.output("envmap", PortType::EnvMap);
    b.addPath("file", PathRole::Input).describe("EXR (lat-long or cube) or Radiance .hdr, relative to the graph file");
    b.addInt("face_res", 128, 0, 4096).describe("cube face resolution of the edit (§4: 128); 0 keeps the file's");
    b.addRotation("rotation").describe("turns the whole map: a light at d moves to R·d");
    b.addFloat("exposure", 0.0, -30.0, 30.0).describe("stops: the map is multiplied by 2^exposure");
}

void evaluate(EvalContext& ctx) {
    const std::string& file = ctx.getPath("file");
    if (file.empty()) throw Error("parameter 'file' names no file");
    CubeMap map = loadEnvMap(file, ctx.getInt("face_res"));
    ctx.checkCancelled();
    const Quat q = ctx.getRotation("rotation");
    if (std::abs(q.w) < 1.0f - 1e-7f) map = rotateMap(map, glm::mat3_cast(q));  // energy kept (core/edit/warp.h)
    const double exposure = ctx.getFloat("exposure");
    if (exposure != 0.0) map *= Rgb(float(std::exp2(exposure)));
    ctx.setOutput("envmap", std::make_shared<EnvMapValue>(std::move(map)));
}

}  // namespace

void registerEnvMap(NodeRegistry& reg) { reg.add("envy.EnvMap", "EnvMap", declare, evaluate); }

}  // namespace envy::nodes
