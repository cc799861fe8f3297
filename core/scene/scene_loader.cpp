// loadSceneDescription() and loadScene(): the `envylight-scene` JSON format
// (docs/scene-format.md), in stages — read, parse, check format and version, upgrade old
// versions one JSON → JSON step at a time, then build with every key checked.
#include "core/scene/scene_loader.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>

#include "core/scene/json_check.h"
#include "core/scene/keyframes_json.h"
#include "core/scene/primitives.h"
#include "core/util/error.h"

namespace envy {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "envylight-scene";
constexpr long long kVersion = kSceneFormatVersion;
/// Sizes as large as a scene may be (scene_description.h).
constexpr double kMaxSize = double(kMaxSceneCoordinate);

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
    // Comments (// and /* */) are allowed: scene files are written by hand.
    return parseJsonText(path, text, "", /*comments=*/true);
}

/// The file's version, once it is known to be a scene file this program reads.
int checkFormatAndVersion(const JsonField& root) {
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
    return int(v);
}

// ---------------------------------------------------------------------------------------
// Upgrades: one JSON → JSON step per version, so that building only knows the newest.

/// Version 1 → 2. Version 2 adds keyframes and nothing else, so a version-1 document is a
/// version-2 one once it says so; keys only version 2 has are refused in a version-1 file
/// rather than silently accepted, since that file was checked against version 1.
json upgradeV1ToV2(json doc, const std::string& path) {
    const JsonField root(doc, path);
    auto refuseKeyframes = [](const JsonField& owner) {
        if (!owner.value().is_object()) return;  // building reports it
        for (const char* k : {"keyframes", "interp"})
            if (owner.has(k)) owner[k].fail("keyframes need version 2 of the format: set \"version\": 2");
    };
    if (root.has("camera")) refuseKeyframes(root["camera"]);
    if (root.has("objects") && root["objects"].value().is_array())
        for (size_t i = 0; i < root["objects"].value().size(); ++i) {
            const JsonField o = root["objects"].at(i);
            if (o.value().is_object() && o.has("transform")) refuseKeyframes(o["transform"]);
        }
    doc["version"] = 2;
    return doc;
}

using UpgradeStep = json (*)(json, const std::string&);
/// kUpgrades[v − 1] takes a version-v document to version v + 1.
constexpr UpgradeStep kUpgrades[] = {upgradeV1ToV2};
static_assert(std::size(kUpgrades) == kVersion - 1, "one upgrade step per older version");

json upgrade(json doc, int version, const std::string& path) {
    for (int v = version; v < kVersion; ++v) doc = kUpgrades[v - 1](std::move(doc), path);
    return doc;
}

// ---------------------------------------------------------------------------------------
// Building (the newest version)

/// "FILE: /pointer" of \p f, where problems found at a frame are reported.
std::string whereOf(const JsonField& f) { return f.file() + ": " + f.pointer(); }

constexpr KeyedProperty kCameraKeyed[] = {
    {"eye", KeyedProperty::Kind::Vec3},
    {"target", KeyedProperty::Kind::Vec3},
    {"up", KeyedProperty::Kind::Vec3},
    {"fov_y_deg", KeyedProperty::Kind::Number, 0.1, 179.0},
};
constexpr std::string_view kCameraFixed[] = {"width", "height"};

CameraDescription buildCamera(const JsonField& c) {
    c.requireObject({"eye", "target", "up", "fov_y_deg", "width", "height", "keyframes", "interp"});
    std::vector<VecCurve> curves =
        parseKeyframes(c, kCameraKeyed, kCameraFixed, "the image size is fixed (a transport has one size)");
    CameraDescription d;
    const Camera defaults;
    // A property is a constant or a curve, never both (parseKeyframes checked it).
    if (curves[0].empty()) d.eye.constant = glm::dvec3(c.requiredVec3("eye"));
    if (curves[1].empty()) d.target.constant = glm::dvec3(c.requiredVec3("target"));
    if (curves[2].empty()) d.up.constant = glm::dvec3(c.vec3("up", defaults.up));
    if (curves[3].empty()) d.fovYDeg.constant.x = float(c.number("fov_y_deg", defaults.fovYDeg, 0.1, 179.0));
    d.eye.curve = std::move(curves[0]);
    d.target.curve = std::move(curves[1]);
    d.up.curve = std::move(curves[2]);
    d.fovYDeg.curve = std::move(curves[3]);
    d.width = int(c.integer("width", defaults.width, 1, 16384));
    d.height = int(c.integer("height", defaults.height, 1, 16384));
    if (c.has("keyframes")) {
        // Checked at every frame by SceneDescription.
        d.where = whereOf(c["keyframes"]);
        return d;
    }
    d.where = whereOf(c);
    Camera cam;
    cam.eye = Vec3(d.eye.constant);
    cam.target = Vec3(d.target.constant);
    cam.up = Vec3(d.up.constant);
    switch (cameraFault(cam)) {
        case CameraFault::None:
            break;
        case CameraFault::OutOfRange:
            for (const char* k : {"eye", "target", "up"})
                if (c.has(k) && !withinSceneRange(c[k].asVec3())) c[k].fail(describeCameraFault(CameraFault::OutOfRange));
            c.fail(describeCameraFault(CameraFault::OutOfRange));
        case CameraFault::TargetAtEye:
            c["target"].fail(describeCameraFault(CameraFault::TargetAtEye));
        case CameraFault::ZeroUp:
            c["up"].fail(describeCameraFault(CameraFault::ZeroUp));
        case CameraFault::UpAlongView:
            (c.has("up") ? c["up"] : c).fail(describeCameraFault(CameraFault::UpAlongView));
    }
    return d;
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

constexpr KeyedProperty kTransformKeyed[] = {
    {"scale", KeyedProperty::Kind::ScalarOrVec3},
    {"rotate_deg", KeyedProperty::Kind::Vec3},
    {"translate", KeyedProperty::Kind::Vec3},
};

void buildTransform(const JsonField& t, ObjectDescription& o) {
    t.requireObject({"scale", "rotate_deg", "translate", "keyframes", "interp"});
    std::vector<VecCurve> curves = parseKeyframes(t, kTransformKeyed);
    o.hasTransform = true;
    if (curves[0].empty() && t.has("scale")) o.scale.constant = keyedValue(t["scale"], kTransformKeyed[0]);
    if (curves[1].empty()) o.rotateDeg.constant = glm::dvec3(t.vec3("rotate_deg", Vec3(0)));
    if (curves[2].empty()) o.translate.constant = glm::dvec3(t.vec3("translate", Vec3(0)));
    o.scale.curve = std::move(curves[0]);
    o.rotateDeg.curve = std::move(curves[1]);
    o.translate.curve = std::move(curves[2]);
    o.where = whereOf(t.has("keyframes") ? t["keyframes"] : t);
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

ObjectDescription buildObject(const JsonField& o, size_t index, const std::filesystem::path& baseDir,
                              std::map<std::string, std::string>& names, std::vector<FileStamp>& inputs) {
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

    ObjectDescription d;
    d.name = "object" + std::to_string(index);
    if (o.has("name")) {
        d.name = o["name"].asString();
        if (d.name.empty()) o["name"].fail("the name is empty");
    }
    if (auto [it, fresh] = names.emplace(d.name, o.pointer()); !fresh)
        (o.has("name") ? o["name"] : o)
            .fail("duplicate object name '" + d.name + "' (also " + it->second + ")");

    d.where = whereOf(o);
    if (o.has("transform")) buildTransform(o["transform"], d);
    d.material = o.has("material") ? buildMaterial(o["material"]) : Material{};

    if (kind == "plane") {
        d.mesh = std::make_shared<const ShapeMesh>(makePlane(float(o.number("size", 1.0, 1e-6, kMaxSize))));
    } else if (kind == "sphere") {
        const float radius = float(o.number("radius", 1.0, 1e-6, kMaxSize));
        const int segments = int(o.integer("segments", 64, 3, 4096));
        d.mesh = std::make_shared<const ShapeMesh>(makeSphere(radius, segments));
    } else {
        const JsonField meshField = o["mesh"];
        const std::string file = (baseDir / meshField.asString()).lexically_normal().string();
        // Stamped before reading, so a change made while it is read is seen as a change.
        inputs.push_back(FileStamp::of(file));
        MeshData mesh;
        try {
            mesh = readMesh(file);
        } catch (const Error& e) {
            meshField.fail(e.what());
        }
        if (o.has("fit")) {
            // "fit" normalises the mesh's size before its transform, so scenes need not
            // know each mesh's native units (armadillo spans ±63, bunny00 ±0.5).
            const float fit = float(o.number("fit", 1.0, 1e-6, kMaxSize));
            d.fit = fitTransform(mesh.positions, fit);
        }
        // No normals: addMesh() computes smooth ones in world space at each frame.
        auto shape = std::make_shared<ShapeMesh>();
        shape->positions = std::move(mesh.positions);
        shape->triangles = std::move(mesh.triangles);
        d.mesh = std::move(shape);
    }
    return d;
}

std::shared_ptr<const SceneDescription> build(const JsonField& root, const std::string& path, int fileVersion,
                                              std::vector<FileStamp> inputs) {
    root.requireObject({"format", "version", "description", "camera", "objects", "transport"});
    if (root.has("description")) root["description"].asString();

    if (!root.has("camera")) root.fail("missing required key 'camera'");
    CameraDescription camera = buildCamera(root["camera"]);
    TransportSettings transport;
    if (root.has("transport")) transport = buildTransport(root["transport"]);

    if (!root.has("objects")) root.fail("missing required key 'objects'");
    const JsonField objects = root["objects"];
    objects.requireArray(1);
    const std::filesystem::path baseDir = std::filesystem::path(path).parent_path();
    std::map<std::string, std::string> names;
    std::vector<ObjectDescription> built;
    for (size_t i = 0; i < objects.value().size(); ++i)
        built.push_back(buildObject(objects.at(i), i, baseDir, names, inputs));
    return std::make_shared<const SceneDescription>(path, fileVersion, std::move(camera), transport,
                                                    std::move(built), std::move(inputs));
}

std::atomic<size_t> descriptionReads{0};

}  // namespace

size_t sceneDescriptionReads() { return descriptionReads.load(); }

std::shared_ptr<const SceneDescription> loadSceneDescription(const std::string& path) {
    ++descriptionReads;
    std::vector<FileStamp> inputs{FileStamp::of(path)};
    const auto text = std::make_shared<const std::string>(readText(path));
    json doc = parse(path, *text);
    const int version = checkFormatAndVersion(JsonField(doc, path, text));
    doc = upgrade(std::move(doc), version, path);
    // Line and column only where the checked document is the file's own text: an upgraded
    // document's pointers name the new layout, not the old file's.
    if (version == kSceneFormatVersion) return build(JsonField(doc, path, text), path, version, std::move(inputs));
    return build(JsonField(doc, path), path, version, std::move(inputs));
}

Scene loadScene(const std::string& path, int frame) { return loadSceneDescription(path)->at(frame); }

Scene loadScene(const std::string& path) { return loadScene(path, kDefaultSceneFrame); }

}  // namespace envy
