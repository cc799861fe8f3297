// envylight convert IN OUT [--to latlong|cube] [--face-res N] [--height H] [--rotate-deg X Y Z]
#include <chrono>
#include <cctype>
#include <cstdio>

#include "app/cli/args.h"
#include "core/edit/warp.h"
#include "core/envmap/convert.h"
#include "core/envmap/envmap_io.h"
#include "core/util/error.h"

namespace envy::cli {

int runConvert(const std::vector<std::string>& argv) {
    Args args("convert", argv, {{"--to", 1}, {"--face-res", 1}, {"--height", 1}, {"--rotate-deg", 3}}, {});
    if (args.helpRequested()) {
        std::puts("usage: envylight convert IN OUT [--to latlong|cube] [--face-res N] [--height H]\n"
                  "                         [--rotate-deg X Y Z]\n"
                  "Reads an EXR or .hdr environment map and writes it as an EXR lat-long or cube map\n"
                  "(with the envmap attribute). --face-res sets the cube face size used internally and\n"
                  "written for cubes; --height sets the lat-long height (width = 2·height).");
        return 0;
    }
    args.requirePositional({"IN", "OUT"});
    const std::string in = args.positional()[0], out = args.positional()[1];
    const std::string to = args.get("--to", "latlong");
    if (to != "latlong" && to != "cube")
        throw Error("convert", "--to must be 'latlong' or 'cube', got '" + to + "'");
    const int faceRes = args.getInt("--face-res", 0);
    if (args.has("--face-res") && (faceRes <= 0 || faceRes > 8192))
        throw Error("convert", "--face-res must be between 1 and 8192, got " + std::to_string(faceRes));
    if (args.has("--height") && (args.getInt("--height", 0) <= 0 || args.getInt("--height", 0) > 16384))
        throw Error("convert", "--height must be between 1 and 16384, got " + args.get("--height"));
    {
        std::string ext = out.size() >= 4 ? out.substr(out.size() - 4) : "";
        for (char& c : ext) c = char(std::tolower((unsigned char)c));
        if (ext != ".exr") throw Error(out, "convert writes OpenEXR files; name the output .exr");
    }
    EnvMapFile file = readEnvMap(in, faceRes);
    CubeMap map = std::move(file.map);
    if (args.has("--rotate-deg")) {
        const std::vector<float> r = args.getFloats("--rotate-deg");
        map = rotateMap(map, eulerXyzDegrees(Vec3(r[0], r[1], r[2])));  // energy kept, suns never lost
    }
    const int height = args.getInt("--height", to == "latlong" && file.layout == EnvmapLayout::LatLong ? file.height : 0);
    const EnvMapWritten written = writeEnvMap(out, map, to == "cube" ? EnvmapLayout::Cube : EnvmapLayout::LatLong, height);
    if (!written.note().empty()) std::printf("note: %s\n", written.note().c_str());
    std::printf("wrote %s (%s, %s)\n", out.c_str(), to.c_str(),
                to == "cube" ? (std::to_string(map.faceRes()) + "² per face").c_str()
                             : (std::to_string(2 * (height ? height : 2 * map.faceRes())) + "×" +
                                std::to_string(height ? height : 2 * map.faceRes()))
                                   .c_str());
    return 0;
}

}  // namespace envy::cli
