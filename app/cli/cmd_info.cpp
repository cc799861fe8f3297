// envylight info FILE: describes an environment map, a scene, a transport cache or a graph.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/cli/args.h"
#include "core/envmap/envmap_io.h"
#include "core/image/exr_io.h"
#include "core/image/hdr_io.h"
#include "core/scene/scene_loader.h"
#include "core/transport/transport_cache.h"
#include "core/util/error.h"
#include "core/util/hash.h"

namespace envy::cli {

namespace {

std::string extensionOf(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    return ext;
}

const char* layoutName(EnvmapLayout l) {
    switch (l) {
        case EnvmapLayout::LatLong: return "lat-long";
        case EnvmapLayout::Cube: return "cube";
        default: return "none";
    }
}

void printEnvMapStats(const std::string& path) {
    const EnvMapFile f = readEnvMap(path);
    const Rgb mean = f.map.mean();
    const Vec3 d = f.map.brightestDirection();
    Rgb peak(0);
    for (const Rgb& t : f.map.texels()) peak = glm::max(peak, t);
    std::printf("  as env map:  %s, read into a cube of %d² per face\n", layoutName(f.layout), f.map.faceRes());
    std::printf("  mean:        %.4g %.4g %.4g (L̄ = %.4g)\n", mean.r, mean.g, mean.b, f.map.meanIntensity());
    std::printf("  peak:        %.4g %.4g %.4g\n", peak.r, peak.g, peak.b);
    std::printf("  brightest:   direction (%.3f, %.3f, %.3f), %.1f° above the horizon\n", d.x, d.y, d.z,
                glm::degrees(std::asin(std::clamp(d.y, -1.0f, 1.0f))));
}

void infoExr(const std::string& path) {
    const ExrInfo i = probeExr(path);
    std::printf("%s: OpenEXR image\n", path.c_str());
    std::printf("  size:        %d×%d (data window at %d,%d; display %d×%d)\n", i.width, i.height, i.dataX, i.dataY,
                i.displayWidth, i.displayHeight);
    std::printf("  storage:     %s, %s compression, %d part%s\n", i.tiled ? "tiled" : "scanline", i.compression.c_str(),
                i.parts, i.parts == 1 ? "" : "s");
    std::string channels;
    for (const auto& c : i.channels) channels += (channels.empty() ? "" : ", ") + c.name + " (" + c.type + ")";
    std::printf("  channels:    %s\n", channels.c_str());
    std::printf("  envmap attr: %s\n", layoutName(i.layout));
    std::printf("  primaries:   %s\n", i.primaries.c_str());
    printEnvMapStats(path);
}

void infoHdr(const std::string& path) {
    const HdrInfo i = probeHdr(path);
    std::printf("%s: Radiance RGBE image\n", path.c_str());
    std::printf("  size:        %d×%d (%s), format %s, exposure %g\n", i.width, i.height, i.resolution.c_str(),
                i.format.c_str(), i.exposure);
    printEnvMapStats(path);
}

void infoScene(const std::string& path) {
    const Scene s = loadScene(path);
    std::printf("%s: envylight scene\n", path.c_str());
    std::printf("  camera:      %d×%d, fov %g°, eye (%g, %g, %g) → target (%g, %g, %g)\n", s.camera.width,
                s.camera.height, s.camera.fovYDeg, s.camera.eye.x, s.camera.eye.y, s.camera.eye.z, s.camera.target.x,
                s.camera.target.y, s.camera.target.z);
    std::printf("  transport:   light 6×%d² texels, %d samples per pixel\n", s.transport.lightFaceRes,
                s.transport.samplesPerPixel);
    std::printf("  geometry:    %zu objects, %zu vertices, %zu triangles\n", s.objects.size(), s.positions.size(),
                s.triangles.size());
    for (const auto& o : s.objects) {
        const Material& m = s.materials[o.materialId];
        std::printf("    %-12s %8u triangles  kd (%g %g %g)  ks (%g %g %g)  exponent %g\n", o.name.c_str(),
                    o.triangleCount, m.kd.r, m.kd.g, m.kd.b, m.ks.r, m.ks.g, m.ks.b, m.exponent);
    }
    std::printf("  mean albedo: %.4g\n", s.meanAlbedo());
    const std::string cache = TransportCache::defaultCacheDir() + "/" +
                              TransportCache::fileNameFor(TransportCache::keyFor(s));
    std::printf("  cache:       %s (%s)\n", cache.c_str(), std::filesystem::exists(cache) ? "present" : "not built");
}

void infoCache(const std::string& path) {
    const TransportCacheInfo i = probeCache(path, true);
    if (!i.readable) throw Error(path, i.problem.empty() ? "unreadable transport cache" : i.problem);
    std::printf("%s: envylight transport cache\n", path.c_str());
    std::printf("  format:      version %u%s\n", i.formatVersion, i.stale ? " (stale: another version)" : "");
    std::printf("  key:         %s (scene %s)\n", hex64(i.key).c_str(), hex64(i.sceneHash).c_str());
    std::printf("  transport:   %d×%d pixels, light 6×%d², %d samples per pixel\n", i.width, i.height, i.lightFaceRes,
                i.samplesPerPixel);
    std::printf("  size:        %.1f MB\n", double(i.fileBytes) / 1e6);
    std::printf("  valid:       %s\n", i.valid ? "yes, every checksum verified" : ("no: " + i.problem).c_str());
    if (!i.valid) throw Error(path, i.problem);
}

}  // namespace

int runGraphInfo(const std::string& path);  // cmd_graph.cpp

int runInfo(const std::vector<std::string>& argv) {
    Args args("info", argv, {}, {});
    if (args.helpRequested()) {
        std::puts("usage: envylight info FILE\n"
                  "Describes an environment map (.exr, .hdr), a scene (.json), a transport cache (.envt)\n"
                  "or a node graph (.envy: nodes, keyframed parameters, connections, problems; exit 2 if any).");
        return 0;
    }
    args.requirePositional({"FILE"});
    const std::string path = args.positional()[0];
    if (!std::filesystem::exists(path)) throw Error(path, "no such file");
    const std::string ext = extensionOf(path);
    if (ext == ".exr")
        infoExr(path);
    else if (ext == ".hdr" || ext == ".pic")
        infoHdr(path);
    else if (ext == ".json")
        infoScene(path);
    else if (ext == ".envt")
        infoCache(path);
    else if (ext == ".envy")
        return runGraphInfo(path);
    else
        throw Error(path, "don't know what this is: expected .exr, .hdr, .json (scene), .envt (transport cache) or .envy (graph)");
    return 0;
}

}  // namespace envy::cli
