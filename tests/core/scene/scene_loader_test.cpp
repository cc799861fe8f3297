// Scene files: a full load, fit/transform placement, every kind of error, and the
// scenes shipped in graphs/scenes/.
#include "core/scene/json_check.h"
#include "core/scene/scene_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/util/error.h"
#include "test_util.h"

namespace envy {
namespace {

using test::TempDir;

/// An axis-aligned box [1,3]×[2,6]×[3,4] as OFF: largest side 4 along y.
const char* kBoxOff =
    "OFF\n8 6 0\n"
    "1 2 3\n3 2 3\n3 6 3\n1 6 3\n1 2 4\n3 2 4\n3 6 4\n1 6 4\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

/// A complete scene around \p objects (a JSON array body) and \p extra root keys.
std::string sceneText(const std::string& objects, const std::string& extra = "") {
    return R"({ "format": "envylight-scene", "version": 1,
  "camera": { "eye": [0, 1.2, 4], "target": [0, 0.4, 0], "up": [0, 1, 0],
              "fov_y_deg": 30, "width": 64, "height": 48 },
  "objects": [ )" +
           objects + " ]" + extra + " }\n";
}

/// The message loadScene() throws, with the scene path replaced by "S" (and the
/// folder by "D") so the expectations read as the user sees them.
std::string loadError(const TempDir& dir, const std::string& text, const std::string& name = "s.scene.json") {
    const std::string path = dir.write(name, text);
    try {
        loadScene(path);
    } catch (const Error& e) {
        std::string m = e.what();
        for (size_t p; (p = m.find(path)) != std::string::npos;) m.replace(p, path.size(), "S");
        const std::string d = dir.path().string();
        for (size_t p; (p = m.find(d)) != std::string::npos;) m.replace(p, d.size(), "D");
        return test::withoutLineColumn(m);
    }
    return "no error";
}

Bounds objectBounds(const Scene& s, size_t i) {
    Bounds b;
    const SceneObject& o = s.objects[i];
    for (uint32_t t = o.firstTriangle; t < o.firstTriangle + o.triangleCount; ++t)
        for (int k = 0; k < 3; ++k) {
            b.lo = glm::min(b.lo, s.positions[s.triangles[t][k]]);
            b.hi = glm::max(b.hi, s.positions[s.triangles[t][k]]);
        }
    return b;
}

void expectVec(const Vec3& a, const Vec3& b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(SceneLoader, LoadsEveryKindOfObject) {
    TempDir dir;
    dir.write("meshes/box.off", kBoxOff);
    const std::string path = dir.write(
        "s.scene.json", sceneText(R"(
        // comments are allowed
        { "name": "box", "mesh": "meshes/box.off",
          "material": { "kd": [0.6, 0.5, 0.4], "ks": 0.2, "exponent": 100 } },
        { "name": "ground", "primitive": "plane", "size": 8, "transform": { "translate": [0, -0.5, 0] } },
        { "primitive": "sphere", "radius": 0.25, "segments": 16 })",
                                  R"(, "transport": { "light_face_res": 16, "samples_per_pixel": 4 })"));
    const Scene s = loadScene(path);
    EXPECT_EQ(s.path, path);
    expectVec(s.camera.eye, Vec3(0, 1.2f, 4));
    expectVec(s.camera.target, Vec3(0, 0.4f, 0));
    EXPECT_EQ(s.camera.width, 64);
    EXPECT_EQ(s.camera.height, 48);
    EXPECT_FLOAT_EQ(s.camera.fovYDeg, 30);
    EXPECT_EQ(s.transport.lightFaceRes, 16);
    EXPECT_EQ(s.transport.samplesPerPixel, 4);

    ASSERT_EQ(s.objects.size(), 3u);
    EXPECT_EQ(s.objects[0].name, "box");
    EXPECT_EQ(s.objects[0].triangleCount, 12u);
    EXPECT_EQ(s.objects[1].triangleCount, 2u);
    EXPECT_EQ(s.objects[2].name, "object2");
    EXPECT_EQ(s.objects[2].triangleCount, 2u * 16u + 2u * 6u * 16u);
    ASSERT_EQ(s.materials.size(), 3u);
    expectVec(s.materials[0].kd, Vec3(0.6f, 0.5f, 0.4f));
    expectVec(s.materials[0].ks, Vec3(0.2f));
    EXPECT_FLOAT_EQ(s.materials[0].exponent, 100);
    // Defaults: kd 0.5, ks 0, exponent 1.
    expectVec(s.materials[1].kd, Vec3(0.5f));
    expectVec(s.materials[1].ks, Vec3(0));
    EXPECT_FLOAT_EQ(s.materials[1].exponent, 1);

    // No fit: the box keeps its native placement.
    const Bounds box = objectBounds(s, 0);
    expectVec(box.lo, Vec3(1, 2, 3));
    expectVec(box.hi, Vec3(3, 6, 4));
    const Bounds ground = objectBounds(s, 1);
    expectVec(ground.lo, Vec3(-4, -0.5f, -4));
    expectVec(ground.hi, Vec3(4, -0.5f, 4));
    const Bounds ball = objectBounds(s, 2);
    expectVec(ball.hi, Vec3(0.25f), 1e-3f);
}

TEST(SceneLoader, DefaultsCameraAndTransportSettings) {
    TempDir dir;
    const Scene s = loadScene(dir.write("s.scene.json", R"({ "format": "envylight-scene", "version": 1,
        "camera": { "eye": [0, 0, 5], "target": [0, 0, 0] },
        "objects": [ { "primitive": "plane" } ] })"));
    EXPECT_EQ(s.camera.width, 256);
    EXPECT_EQ(s.camera.height, 256);
    EXPECT_FLOAT_EQ(s.camera.fovYDeg, 30);
    expectVec(s.camera.up, Vec3(0, 1, 0));
    EXPECT_EQ(s.transport.lightFaceRes, 32);
    EXPECT_EQ(s.transport.samplesPerPixel, 9);
    expectVec(objectBounds(s, 0).hi, Vec3(0.5f, 0, 0.5f));
}

TEST(SceneLoader, FitThenScaleRotateTranslate) {
    TempDir dir;
    dir.write("box.off", kBoxOff);
    // fit 2: box 2×4×1 → 1×2×0.5 centred at 0; scale [2,1,1] → 2×2×0.5; rotate 90° about
    // Y swaps x and z extents → 0.5×2×2; translate by (1, 0, 0).
    const Scene s = loadScene(dir.write("s.scene.json", sceneText(R"(
        { "mesh": "box.off", "fit": 2,
          "transform": { "scale": [2, 1, 1], "rotate_deg": [0, 90, 0], "translate": [1, 0, 0] } })")));
    const Bounds b = objectBounds(s, 0);
    expectVec(b.lo, Vec3(0.75f, -1, -1));
    expectVec(b.hi, Vec3(1.25f, 1, 1));

    // A uniform scale as a number, and X rotation: y → z.
    const Scene t = loadScene(dir.write("t.scene.json", sceneText(R"(
        { "mesh": "box.off", "fit": 1, "transform": { "scale": 3, "rotate_deg": [90, 0, 0] } })")));
    const Bounds c = objectBounds(t, 0);
    expectVec(c.lo, Vec3(-0.75f, -0.375f, -1.5f));
    expectVec(c.hi, Vec3(0.75f, 0.375f, 1.5f));
    // Smooth normals come out unit and (for a box, at corners) diagonal-ish.
    for (const Vec3& n : t.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
}

TEST(JsonPointerOffset, FindsEachValueWhereItStarts) {
    const std::string text = "{ \"a\": [1, {\"b/c\": \"x]}\", \"d~e\": [ [], {\"f\": true} ]}],\n"
                             "  \"g\\u0068\": -2.5e3 }";
    auto at = [&](const char* pointer) -> std::string {
        const auto o = jsonPointerOffset(text, pointer);
        return o ? text.substr(*o, 6) : std::string("none");
    };
    EXPECT_EQ(at(""), "{ \"a\":");
    EXPECT_EQ(at("/a"), "[1, {\"");
    EXPECT_EQ(at("/a/0"), "1, {\"b");
    EXPECT_EQ(at("/a/1/b~1c"), "\"x]}\",");      // a string holding brackets is skipped whole
    EXPECT_EQ(at("/a/1/d~0e/1/f"), "true} ");      // "~0" is "~", "~1" is "/"
    EXPECT_EQ(at("/gh"), "-2.5e3");                // keys compare decoded (\u0068 is "h")
    for (const char* absent : {"/b", "/a/2", "/a/x", "/a/0/q", "/a/1/b~1c/0"}) EXPECT_EQ(at(absent), "none") << absent;
    // Comments (graph files allow them) are skipped, brackets and quotes in them too.
    const std::string commented = "{ // a [ \"\n \"p\": /* ] { */ [0, /* x */ 7], \"q\": 2// end\n }";
    const auto p1 = jsonPointerOffset(commented, "/p/1");
    ASSERT_TRUE(p1.has_value());
    EXPECT_EQ(commented.substr(*p1, 2), "7]");
    const auto q = jsonPointerOffset(commented, "/q");
    ASSERT_TRUE(q.has_value());
    EXPECT_EQ(commented.substr(*q, 2), "2/");
}

TEST(SceneLoader, SemanticErrorsSayLineAndColumn) {
    TempDir dir;
    // The bad value, the ball's radius, is on line 5 at column 56.
    const std::string path = dir.write("s.scene.json", R"({ "format": "envylight-scene", "version": 2,
  "camera": { "eye": [0, 1, 4], "target": [0, 0.5, 0], "width": 16, "height": 12 },
  "objects": [
    { "name": "ground", "primitive": "plane", "size": 4 },
    { "name": "ball", "primitive": "sphere", "radius": -1 } ] })");
    std::string m = test::errorOf(dir, [&] { loadScene(path); });
    EXPECT_EQ(m.substr(0, m.find(": ", m.find("/objects"))), "D/s.scene.json:5:56: /objects/1/radius") << m;
    // A version-1 file is upgraded before it is checked; its pointers name the upgraded
    // document, so it is located by pointer only.
    const std::string v1 = dir.write("v1.scene.json", R"({ "format": "envylight-scene", "version": 1,
  "camera": { "eye": [0, 1, 4], "target": [0, 0.5, 0], "width": 16, "height": 12 },
  "objects": [ { "name": "ball", "primitive": "sphere", "radius": -1 } ] })");
    m = test::errorOf(dir, [&] { loadScene(v1); });
    EXPECT_NE(m.find("D/v1.scene.json: /objects/0/radius"), std::string::npos) << m;
}

TEST(SceneLoader, FileAndSyntaxErrors) {
    TempDir dir;
    const std::string missing = dir.file("missing.scene.json");
    try {
        loadScene(missing);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), missing + ": cannot open scene file");
    }
    EXPECT_EQ(
        loadError(dir, "{\n  \"format\": \"envylight-scene\",\n  \"version\" 1\n}"),
        "S:3:13: syntax error while parsing object separator - unexpected number literal; expected ':'");
    EXPECT_EQ(loadError(dir, "{ \"format\": tru }"),
              "S:1:16: syntax error while parsing value - invalid literal; last read: '\"format\": tru '");
    EXPECT_EQ(loadError(dir, "[1, 2]"), "S: /: expected an object, found an array of 2");
    EXPECT_EQ(loadError(dir, "{ \"version\": 1 }"),
              "S: /: missing key 'format': not an envylight scene file");
    EXPECT_EQ(loadError(dir, "{ \"format\": \"envylight-graph\", \"version\": 1 }"),
              "S: /format: expected \"envylight-scene\", found the string \"envylight-graph\": not an "
              "envylight scene file");
    EXPECT_EQ(loadError(dir, "{ \"format\": \"envylight-scene\" }"), "S: /: missing key 'version'");
    EXPECT_EQ(loadError(dir, "{ \"format\": \"envylight-scene\", \"version\": 3 }"),
              "S: /version: the file is version 3, newer than this program, which reads up to version 2; "
              "update envyLight to load it");
    EXPECT_EQ(loadError(dir, "{ \"format\": \"envylight-scene\", \"version\": 0 }"),
              "S: /version: version must be at least 1, found 0");
    EXPECT_EQ(loadError(dir, "{ \"format\": \"envylight-scene\", \"version\": \"1\" }"),
              "S: /version: expected an integer, found the string \"1\"");
}

TEST(SceneLoader, KeyTypeAndRangeErrorsNameTheirJsonPath) {
    TempDir dir;
    dir.write("box.off", kBoxOff);
    const std::string box = R"({ "mesh": "box.off" })";
    EXPECT_EQ(loadError(dir, sceneText(R"({ "mesh": "box.off", "materal": { "kd": 0.5 } })")),
              "S: /objects/0/materal: unknown key (did you mean 'material'?)");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "primitive": "plane", "material": { "exponnet": 5 } })")),
              "S: /objects/0/material/exponnet: unknown key (did you mean 'exponent'?)");
    EXPECT_EQ(loadError(dir, sceneText(box, R"(, "lights": [])")), "S: /lights: unknown key");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "mesh": "box.off", "size": 3 })")),
              "S: /objects/0/size: not a key of mesh objects");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "primitive": "plane", "radius": 3 })")),
              "S: /objects/0/radius: not a key of plane objects");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "primitive": "shpere" })")),
              "S: /objects/0/primitive: unknown primitive \"shpere\" (known: \"plane\", \"sphere\"); did you "
              "mean 'sphere'?");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "name": "x" })")),
              "S: /objects/0: needs a 'mesh' file or a 'primitive'");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "mesh": "box.off", "primitive": "plane" })")),
              "S: /objects/0: has both 'mesh' and 'primitive': give one");
    EXPECT_EQ(loadError(dir, sceneText(box + ", " + R"({ "name": "object0", "primitive": "plane" })")),
              "S: /objects/1/name: duplicate object name 'object0' (also /objects/0)");
    EXPECT_EQ(
        loadError(dir, sceneText(R"({ "name": "object1", "primitive": "plane" }, { "primitive": "plane" })")),
        "S: /objects/1: duplicate object name 'object1' (also /objects/0)");
    EXPECT_EQ(loadError(dir, sceneText("")), "S: /objects: expected at least 1 element, found 0");

    auto cam = [&](const std::string& camera) {
        return loadError(dir, "{ \"format\": \"envylight-scene\", \"version\": 1, \"camera\": " + camera +
                                  ", \"objects\": [ { \"primitive\": \"plane\" } ] }");
    };
    EXPECT_EQ(cam(R"({ "eye": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": "30" })"),
              "S: /camera/fov_y_deg: expected a number, found the string \"30\"");
    EXPECT_EQ(cam(R"({ "eye": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 180 })"),
              "S: /camera/fov_y_deg: must be between 0.1 and 179, found 180");
    EXPECT_EQ(cam(R"({ "eye": [0, 0, 5], "target": [0, 0] })"),
              "S: /camera/target: expected an array of three numbers, found an array of 2");
    EXPECT_EQ(cam(R"({ "eye": [0, 0, 5], "target": [0, 0, "a"] })"),
              "S: /camera/target/2: expected a number, found the string \"a\"");
    EXPECT_EQ(cam(R"({ "eye": [0, 0, 5], "target": [0, 0, 0], "width": 12.5 })"),
              "S: /camera/width: expected an integer, found the number 12.5");
    EXPECT_EQ(cam(R"({ "eye": [0, 0, 5], "target": [0, 0, 0], "height": 0 })"),
              "S: /camera/height: must be between 1 and 16384, found 0");
    EXPECT_EQ(cam(R"({ "eye": [0, 5, 0], "target": [0, 0, 0] })"),
              "S: /camera: the up vector is parallel to the viewing direction");
    EXPECT_EQ(cam(R"({ "eye": [1, 1, 1], "target": [1, 1, 1] })"),
              "S: /camera/target: the camera target coincides with its eye");
    EXPECT_EQ(cam(R"({ "target": [1, 1, 1] })"), "S: /camera: missing required key 'eye'");

    EXPECT_EQ(loadError(dir, sceneText(box, R"(, "transport": { "samples_per_pixel": 8 })")),
              "S: /transport/samples_per_pixel: must be a square number (samples are stratified on a k×k "
              "grid), found 8");
    EXPECT_EQ(loadError(dir, sceneText(box, R"(, "transport": { "light_face_res": 24 })")),
              "S: /transport/light_face_res: must be a power of two (the Haar wavelet basis halves faces), "
              "found 24");
    EXPECT_EQ(loadError(dir, sceneText(box, R"(, "transport": { "light_face_res": 0 })")),
              "S: /transport/light_face_res: must be between 1 and 1024, found 0");

    EXPECT_EQ(loadError(dir, sceneText(R"({ "primitive": "plane", "material": { "kd": [0.5, 1.5, 0.5] } })")),
              "S: /objects/0/material/kd: reflectance components must be between 0 and 1, found 1.5");
    EXPECT_EQ(
        loadError(dir,
                  sceneText(R"({ "primitive": "plane", "material": { "kd": 0.7, "ks": [0.1, 0.4, 0.1] } })")),
        "S: /objects/0/material: kd + ks = 1.1 in channel g: above 1 the material reflects more light "
        "than it "
        "receives");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "primitive": "sphere", "segments": 2 })")),
              "S: /objects/0/segments: must be between 3 and 4096, found 2");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "mesh": "box.off", "fit": -1 })")),
              "S: /objects/0/fit: must be between 1e-06 and 1e+18, found -1");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "mesh": "box.off", "transform": { "scale": [1, 0, 1] } })")),
              "S: /objects/0/transform/scale: scale must not be zero (the object would be flat)");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "mesh": "box.off", "transform": { "rotate": [0, 90, 0] } })")),
              "S: /objects/0/transform/rotate: unknown key (did you mean 'rotate_deg'?)");
}

// Issue 12: finite doubles that overflow a float (1e39, 1e308) passed and aborted inside
// Embree (ray.valid()) or made the object vanish; so did floats beyond Embree's ray range.
TEST(SceneLoader, NumbersBeyondSinglePrecisionOrTheRayTracersRangeAreRefused) {
    TempDir dir;
    dir.write("box.off", kBoxOff);
    auto cam = [&](const std::string& camera) {
        return loadError(dir, "{ \"format\": \"envylight-scene\", \"version\": 2, \"camera\": " + camera +
                                  ", \"objects\": [ { \"primitive\": \"plane\" } ] }");
    };
    const std::string tooLarge = " is too large: values are used in single precision, which holds up to ±3.40282e+38";
    EXPECT_EQ(cam(R"({ "eye": [0, 0, 1e39], "target": [0, 0, 0] })"), "S: /camera/eye/2: 1e+39" + tooLarge);
    EXPECT_EQ(cam(R"({ "eye": [0, 0, 5], "target": [-1e308, 0, 0] })"), "S: /camera/target/0: -1e+308" + tooLarge);
    EXPECT_EQ(cam(R"({ "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1e39, 0] })"),
              "S: /camera/up/1: 1e+39" + tooLarge);
    // A float, but beyond the rays Embree traces; it was reported as a parallel up vector.
    EXPECT_EQ(cam(R"({ "eye": [0, 0, 1e30], "target": [0, 0, 0] })"),
              "S: /camera/eye: a coordinate is beyond ±1e+18, the range the ray tracer works in");
    EXPECT_EQ(cam(R"({ "target": [0, 0, 0], "keyframes": [ { "frame": 1, "eye": [0, 0, 4] },
                                                          { "frame": 10, "eye": [0, 0, 1e30] } ] })"),
              "S: /camera/keyframes: at frame 2: a coordinate is beyond ±1e+18, the range the ray tracer works in");
    EXPECT_EQ(cam(R"({ "target": [0, 0, 0], "keyframes": [ { "frame": 1, "eye": [0, 0, 4] },
                                                          { "frame": 10, "eye": [0, 0, 1e39] } ] })"),
              "S: /camera/keyframes/1/eye/2: 1e+39" + tooLarge);

    auto object = [&](const std::string& o) { return loadError(dir, sceneText(o)); };
    EXPECT_EQ(object(R"({ "mesh": "box.off", "transform": { "translate": [1e39, 0, 0] } })"),
              "S: /objects/0/transform/translate/0: 1e+39" + tooLarge);
    EXPECT_EQ(object(R"({ "mesh": "box.off", "transform": { "scale": 1e308 } })"),
              "S: /objects/0/transform/scale: 1e+308" + tooLarge);
    // Finite floats that the transform takes beyond the range: the box vanished.
    EXPECT_EQ(object(R"({ "mesh": "box.off", "transform": { "scale": 1e30 } })"),
              "S: /objects/0/transform: the transform puts vertex 0 beyond ±1e+18, the range the ray tracer works in");
    EXPECT_EQ(object(R"({ "primitive": "sphere", "radius": 1e39 })"),
              "S: /objects/0/radius: must be between 1e-06 and 1e+18, found 1e+39");
    EXPECT_EQ(object(R"({ "primitive": "plane", "size": 1e19 })"),
              "S: /objects/0/size: must be between 1e-06 and 1e+18, found 1e+19");
    // A number beyond even a double: located, not nlohmann's "[json.exception.out_of_range.406]".
    EXPECT_EQ(object(R"({ "primitive": "plane", "size": 1e400 })"),
              "S:4:48: the number 1e400 is beyond the range of a double (±1.8e308)");
    // The largest accepted values still load.
    EXPECT_EQ(object(R"({ "mesh": "box.off", "transform": { "translate": [1e17, 0, 0] } })"), "no error");
}

TEST(SceneLoader, MeshErrorsCarryTheJsonPathAndTheMeshLocation) {
    TempDir dir;
    EXPECT_EQ(loadError(dir, sceneText(R"({ "mesh": "meshes/missing.off" })")),
              "S: /objects/0/mesh: D/meshes/missing.off: mesh file not found");
    dir.write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
    EXPECT_EQ(loadError(dir, sceneText(R"({ "mesh": "bad.off" })")),
              "S: /objects/0/mesh: D/bad.off:6: face 0: vertex index 7 out of range (0..2)");
    // Paths are relative to the scene file, not the working directory.
    dir.write("sub/box.off", kBoxOff);
    const Scene s = loadScene(dir.write("sub/deeper/s.scene.json", sceneText(R"({ "mesh": "../box.off" })")));
    EXPECT_EQ(s.objects[0].triangleCount, 12u);
}

TEST(SceneLoader, ShippedScenesLoadWithObjectsOnTheGroundAndInViewAtEveryFrame) {
    const bool samples = !test::sampleMesh("bunny00.off").empty();
    const std::filesystem::path dir = std::filesystem::path(ENVY_SOURCE_DIR) / "graphs" / "scenes";
    int count = 0, animated = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string p = entry.path().string();
        if (!p.ends_with(".scene.json")) continue;
        std::ifstream in(p);
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        // Scenes of the sample meshes need scripts/fetch-samples.sh; primitive scenes do not.
        if (!samples && text.find("data/samples/") != std::string::npos) continue;
        ++count;
        SCOPED_TRACE(p);
        const auto description = loadSceneDescription(p);
        const std::optional<KeyRange> range = description->keyRange();
        animated += description->animated();
        for (int frame = range ? range->first : 1; frame <= (range ? range->last : 1); ++frame) {
            SCOPED_TRACE("frame " + std::to_string(frame));
            const Scene s = description->at(frame);
            size_t ground = s.objects.size();
            for (size_t i = 0; i < s.objects.size(); ++i)
                if (s.objects[i].name == "ground") ground = i;
            ASSERT_LT(ground, s.objects.size());
            const float groundY = objectBounds(s, ground).hi.y;
            for (size_t i = 0; i < s.objects.size(); ++i) {
                if (i == ground) continue;
                const Bounds b = objectBounds(s, i);
                // Resting on the plane: touching it, not floating, not sunk.
                EXPECT_NEAR(b.lo.y, groundY, 2e-3f) << s.objects[i].name;
                // Framed: every bounding-box corner projects inside the image.
                for (int c = 0; c < 8; ++c) {
                    const Vec3 corner((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y,
                                      (c & 4) ? b.hi.z : b.lo.z);
                    Vec2 px;
                    ASSERT_TRUE(s.camera.project(corner, &px));
                    EXPECT_GT(px.x, 0);
                    EXPECT_LT(px.x, s.camera.width);
                    EXPECT_GT(px.y, 0);
                    EXPECT_LT(px.y, s.camera.height);
                }
            }
        }
    }
    EXPECT_GE(count, samples ? 4 : 1);
    EXPECT_GE(animated, 1) << "graphs/scenes/ holds an animated sample";
}

TEST(SceneLoader, DemoSceneMatchesThePaperSettings) {
    if (test::sampleMesh("bunny00.off").empty())
        GTEST_SKIP() << "sample meshes not installed (scripts/fetch-samples.sh)";
    const Scene s = loadScene(std::string(ENVY_SOURCE_DIR) + "/graphs/scenes/bunny-sunset.scene.json");
    EXPECT_EQ(s.camera.width, 256);
    EXPECT_EQ(s.camera.height, 256);
    EXPECT_EQ(s.transport.lightFaceRes, 32);
    EXPECT_EQ(s.transport.samplesPerPixel, 9);
    EXPECT_EQ(s.objects[0].triangleCount, 75408u);
}

}  // namespace
}  // namespace envy
