// envy.EnvMap: an environment map from a file (EXR lat-long or cube, Radiance .hdr), as a cube
// map at the edit resolution (§4: 128² per face), turned and exposed.
#include <cmath>
#include <filesystem>

#include "core/edit/warp.h"
#include "core/envmap/envmap_io.h"
#include "core/util/hash.h"
#include "nodes/resources.h"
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

/// The file's map at \p faceRes, turned by \p q: read and resampled once per file content
/// and settings while any value holds it. Decoding and resampling a 1024×512 HDRI take
/// ~100–300 ms, so without this an exposure change re-read the file every time. It is kept
/// as one basis map (nodes/linear_map.h), so the renders made of it are found again too.
std::shared_ptr<const LinearMap> turnedMap(const std::string& file, int faceRes, const Quat& q, EvalContext& ctx) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    const auto mtime = std::filesystem::last_write_time(file, ec).time_since_epoch().count();
    const uint64_t key = Hasher(11).str(file).pod(uint64_t(size)).pod(int64_t(mtime)).pod(faceRes).pod(q).digest();
    return ctx.resources().acquire<LinearMap>(key, [&] {
        CubeMap map = loadEnvMap(file, faceRes);
        ctx.checkCancelled();
        if (std::abs(q.w) < 1.0f - 1e-7f) map = rotateMap(map, glm::mat3_cast(q));  // energy kept (core/edit/warp.h)
        return LinearMap::of(std::move(map));
    });
}

void evaluate(EvalContext& ctx) {
    const std::string& file = ctx.getPath("file");
    if (file.empty()) throw Error("parameter 'file' names no file");
    auto map = turnedMap(file, ctx.getInt("face_res"), ctx.getRotation("rotation"), ctx);
    // Exposure is a weight on the shared map (nodes/linear_map.h): no texel is touched, and a
    // Render downstream whose other inputs are unchanged re-composes instead of relighting.
    const double exposure = ctx.getFloat("exposure");
    if (exposure != 0.0) map = LinearMap::scaled(*map, Rgb(float(std::exp2(exposure))));
    ctx.setOutput("envmap", std::make_shared<EnvMapValue>(std::move(map)));
}

}  // namespace

void registerEnvMap(NodeRegistry& reg) { reg.add("envy.EnvMap", "EnvMap", declare, evaluate); }

}  // namespace envy::nodes
