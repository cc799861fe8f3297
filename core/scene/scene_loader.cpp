// loadScene(): the `envylight-scene` JSON format (docs/scene-format.md), in stages —
// read, parse, check format and version, then build with every key checked.
#include "core/scene/scene_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "core/scene/json_check.h"
#include "core/scene/primitives.h"
#include "core/util/error.h"

namespace envy {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "envylight-scene";
/// The newest version this program reads. Version 1 is the first; a future version 2
/// adds an upgrade step (v1 JSON → v2 JSON) run before building, so old files keep
/// loading, and files newer than this are refused.
constexpr long long kVersion = 1;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::error_code ec;
    if (!in || std::filesystem::is_directory(path, ec)) throw Error(path, "cannot open scene file");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw Error(path, "cannot read scene file");
    return ss.str();
}

json parse(const std::string& path, const std::string& text) {
    try {
        // Comments (// and /* */) are allowed: scene files are written by hand.
        return json::parse(text, nullptr, true, true);
    } catch (const json::parse_error& e) {
        // nlohmann reports "[json.exception.parse_error.101] parse error at line L, column C:
        // syntax error while parsing …"; keep the cause, put our own file:line:col first.
        std::string msg = e.what();
        if (size_t p = msg.find("parse error"); p != std::string::npos) {
            if (size_t colon = msg.find(": ", p); colon != std::string::npos) msg = msg.substr(colon + 2);
        }
        // e.byte counts the bytes read, the offending one included.
        const size_t byte = e.byte > 0 ? size_t(e.byte) - 1 : 0;
        throw Error(lineColumnOf(path, text, byte), msg);
    }
}

void checkFormatAndVersion(const JsonField& root) {
    if (!root.value().is_object()) root.fail("expected an object, found " + describeJson(root.value()));
    if (!root.has("format")) root.fail("missing key 'format': not an envylight scene file");
    const JsonField format = root["format"];
    if (!format.value().is_string() || format.value().get<std::string>() != kFormat)
        format.fail(std::string("expected \"") + kFormat + "\", found " + describeJson(format.value()) +
                    ": not an envylight scene file");
    if (!root.has("version")) root.fail("missing key 'version'");
    const JsonField version = root["version"];
    const long long v = version.asInteger();
    if (v > kVersion)
        version.fail("the file is version " + std::to_string(v) +
                     ", newer than this program, which reads up to version " + std::to_string(kVersion) +
                     "; update envyLight to load it");
    if (v < 1) version.fail("version must be at least 1, found " + std::to_string(v));
}

Camera buildCamera(const JsonField& c) {
    c.requireObject({"eye", "target", "up", "fov_y_deg", "width", "height"});
    Camera cam;
    cam.eye = c.requiredVec3("eye");
    cam.target = c.requiredVec3("target");
    cam.up = c.vec3("up", Vec3(0, 1, 0));
    cam.fovYDeg = float(c.number("fov_y_deg", cam.fovYDeg, 0.1, 179.0));
    cam.width = int(c.integer("width", cam.width, 1, 16384));
    cam.height = int(c.integer("height", cam.height, 1, 16384));
    const Vec3 forward = cam.target - cam.eye;
    if (glm::length(forward) < 1e-6f) c["target"].fail("the camera target coincides with its eye");
    if (glm::length(cam.up) < 1e-6f) c["up"].fail("the up vector is zero");
    if (glm::length(glm::cross(glm::normalize(forward), glm::normalize(cam.up))) < 1e-4f)
        (c.has("up") ? c["up"] : c).fail("the up vector is parallel to the viewing direction");
    return cam;
}

TransportSettings buildTransport(const JsonField& t) {
    t.requireObject({"light_face_res", "samples_per_pixel"});
    TransportSettings s;
    s.lightFaceRes = int(t.integer("light_face_res", s.lightFaceRes, 1, 1024));
    if ((s.lightFaceRes & (s.lightFaceRes - 1)) != 0)
        t["light_face_res"].fail("must be a power of two (the Haar wavelet basis halves faces), found " +
                                 std::to_string(s.lightFaceRes));
    s.samplesPerPixel = int(t.integer("samples_per_pixel", s.samplesPerPixel, 1, 1024));
    const int root = int(std::lround(std::sqrt(double(s.samplesPerPixel))));
    if (root * root != s.samplesPerPixel)
        t["samples_per_pixel"].fail("must be a square number (samples are stratified on a k×k grid), found " +
                                    std::to_string(s.samplesPerPixel));
    return s;
}

Rgb reflectance(const JsonField& m, const char* key, float fallback) {
    if (!m.has(key)) return Rgb(fallback);
    const JsonField f = m[key];
    const Rgb c = f.asScalarOrVec3();
    for (int i = 0; i < 3; ++i)
        if (!(c[i] >= 0.0f && c[i] <= 1.0f))
            f.fail("reflectance components must be between 0 and 1, found " + formatNumber(c[i]));
    return c;
}

Material buildMaterial(const JsonField& m) {
    m.requireObject({"kd", "ks", "exponent"});
    Material mat;
    mat.kd = reflectance(m, "kd", 0.5f);
    mat.ks = reflectance(m, "ks", 0.0f);
    mat.exponent = float(m.number("exponent", 1.0, 0.0, 1e6));
    for (int i = 0; i < 3; ++i)
        if (mat.kd[i] + mat.ks[i] > 1.0f + 1e-6f)
            m.fail("kd + ks = " + formatNumber(mat.kd[i] + mat.ks[i]) + " in channel " + "rgb"[i] +
                   ": above 1 the material reflects more light than it receives");
    return mat;
}

glm::mat4 buildTransform(const JsonField& t) {
    t.requireObject({"scale", "rotate_deg", "translate"});
    Vec3 scale(1.0f);
    if (t.has("scale")) {
        const JsonField s = t["scale"];
        scale = s.asScalarOrVec3();
        for (int i = 0; i < 3; ++i)
            if (scale[i] == 0.0f) s.fail("scale must not be zero (the object would be flat)");
    }
    return composeTransform(scale, t.vec3("rotate_deg", Vec3(0)), t.vec3("translate", Vec3(0)));
}

/// Keys each kind of object takes; a key valid for another kind is reported as such.
constexpr std::string_view kMeshKeys[] = {"name", "mesh", "fit", "transform", "material"};
constexpr std::string_view kPlaneKeys[] = {"name", "primitive", "size", "transform", "material"};
constexpr std::string_view kSphereKeys[] = {"name",     "primitive", "radius",
                                            "segments", "transform", "material"};

void checkObjectKeys(const JsonField& o, std::span<const std::string_view> allowed, const char* kind) {
    for (const char* k : {"mesh", "fit", "size", "radius", "segments", "primitive"}) {
        if (o.has(k) && std::find(allowed.begin(), allowed.end(), k) == allowed.end())
            o[k].fail(std::string("not a key of ") + kind + " objects");
    }
    o.requireObject(allowed);
}

void buildObject(Scene& scene, const JsonField& o, size_t index, const std::filesystem::path& baseDir,
                 std::map<std::string, std::string>& names) {
    if (!o.value().is_object()) o.fail("expected an object, found " + describeJson(o.value()));
    const bool isMesh = o.has("mesh"), isPrim = o.has("primitive");
    if (isMesh == isPrim)
        o.fail(isMesh ? "has both 'mesh' and 'primitive': give one" : "needs a 'mesh' file or a 'primitive'");

    // Keys first, so a misspelt key is reported before anything it may have caused.
    std::string kind = "mesh";
    if (isPrim) {
        kind = o["primitive"].asString();
        if (kind != "plane" && kind != "sphere") {
            std::string what = "unknown primitive \"" + kind + "\" (known: \"plane\", \"sphere\")";
            if (auto hint = closestMatch(kind, {"plane", "sphere"}))
                what += "; did you mean '" + *hint + "'?";
            o["primitive"].fail(what);
        }
    }
    const std::span<const std::string_view> keys =
        kind == "mesh"    ? std::span<const std::string_view>(kMeshKeys)
        : kind == "plane" ? std::span<const std::string_view>(kPlaneKeys)
                          : std::span<const std::string_view>(kSphereKeys);
    checkObjectKeys(o, keys, kind.c_str());

    std::string name = "object" + std::to_string(index);
    if (o.has("name")) {
        name = o["name"].asString();
        if (name.empty()) o["name"].fail("the name is empty");
    }
    if (auto [it, fresh] = names.emplace(name, o.pointer()); !fresh)
        (o.has("name") ? o["name"] : o)
            .fail("duplicate object name '" + name + "' (also " + it->second + ")");

    glm::mat4 toWorld = o.has("transform") ? buildTransform(o["transform"]) : glm::mat4(1.0f);
    const Material material = o.has("material") ? buildMaterial(o["material"]) : Material{};

    if (kind == "plane") {
        addShape(scene, name, makePlane(float(o.number("size", 1.0, 1e-6, kInf))), toWorld, material);
    } else if (kind == "sphere") {
        const float radius = float(o.number("radius", 1.0, 1e-6, kInf));
        const int segments = int(o.integer("segments", 64, 3, 4096));
        addShape(scene, name, makeSphere(radius, segments), toWorld, material);
    } else {
        const JsonField meshField = o["mesh"];
        const std::filesystem::path file = baseDir / meshField.asString();
        MeshData mesh;
        try {
            mesh = readMesh(file.lexically_normal().string());
        } catch (const Error& e) {
            meshField.fail(e.what());
        }
        if (o.has("fit")) {
            // "fit" normalises the mesh's size before its transform, so scenes need not
            // know each mesh's native units (armadillo spans ±63, bunny00 ±0.5).
            const float fit = float(o.number("fit", 1.0, 1e-6, kInf));
            toWorld = toWorld * fitTransform(mesh.positions, fit);
        }
        addMesh(scene, name, mesh.positions, mesh.triangles, {}, toWorld, material);
    }
}

Scene build(const JsonField& root, const std::string& path) {
    root.requireObject({"format", "version", "description", "camera", "objects", "transport"});
    Scene scene;
    scene.path = path;
    if (root.has("description")) root["description"].asString();

    if (!root.has("camera")) root.fail("missing required key 'camera'");
    scene.camera = buildCamera(root["camera"]);
    if (root.has("transport")) scene.transport = buildTransport(root["transport"]);

    if (!root.has("objects")) root.fail("missing required key 'objects'");
    const JsonField objects = root["objects"];
    objects.requireArray(1);
    const std::filesystem::path baseDir = std::filesystem::path(path).parent_path();
    std::map<std::string, std::string> names;
    for (size_t i = 0; i < objects.value().size(); ++i) buildObject(scene, objects.at(i), i, baseDir, names);
    return scene;
}

}  // namespace

Scene loadScene(const std::string& path) {
    const std::string text = readText(path);
    const json doc = parse(path, text);
    const JsonField root(doc, path);
    checkFormatAndVersion(root);
    return build(root, path);
}

}  // namespace envy
