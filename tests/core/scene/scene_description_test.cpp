// Scenes at frames: animated transforms and cameras against independently built scenes,
// version-1 files unchanged, content hashes equal exactly where frames look the same, and
// meshes read once per file, not per frame.
#include "core/scene/scene_description.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "core/scene/primitives.h"
#include "core/scene/scene_loader.h"
#include "core/util/error.h"
#include "test_util.h"

namespace envy {
namespace {

using test::TempDir;

const char* kCamera =
    R"("camera": { "eye": [0, 1.5, 5], "target": [0, 0.5, 0], "fov_y_deg": 35, "width": 20, "height": 10 })";

/// A scene with one sphere whose transform body is \p transform, over a plane.
std::string ballScene(const std::string& transform, int version = 2, const std::string& camera = kCamera) {
    return R"({ "format": "envylight-scene", "version": )" + std::to_string(version) + ", " + camera + R"(,
  "objects": [ { "name": "ball", "primitive": "sphere", "radius": 0.5, "segments": 12,
                 "material": { "kd": 0.4, "ks": 0.3, "exponent": 20 }, "transform": { )" +
           transform + R"( } },
               { "name": "ground", "primitive": "plane", "size": 6 } ],
  "transport": { "light_face_res": 4, "samples_per_pixel": 1 } })";
}

/// \p v with every digit a double has, so JSON reads back the very same double.
std::string exact(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

void expectSameScene(const Scene& a, const Scene& b) {
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.normals, b.normals);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.camera.eye, b.camera.eye);
    EXPECT_EQ(a.camera.target, b.camera.target);
    EXPECT_EQ(a.camera.fovYDeg, b.camera.fovYDeg);
    EXPECT_EQ(a.contentHash(), b.contentHash());
}

TEST(SceneDescription, AnimatedTranslateMatchesAStaticSceneAtTheInterpolatedValue) {
    TempDir dir;
    const auto d = loadSceneDescription(dir.write("a.scene.json", ballScene(R"(
        "interp": "smooth",
        "keyframes": [ { "frame": 1, "translate": [-1, 0.5, 0] },
                       { "frame": 9, "translate": [2, 0.5, -1], "interp": "linear" } ])")));
    EXPECT_TRUE(d->animated());
    EXPECT_EQ(d->keyRange(), (KeyRange{1, 9}));
    for (int f : {-3, 1, 2, 5, 8, 9, 20}) {
        SCOPED_TRACE(f);
        // Smooth (the list's default) from key 1 to key 2: smoothstep in time; held outside.
        const double s = std::clamp((f - 1) / 8.0, 0.0, 1.0), e = s * s * (3 - 2 * s);
        const std::string translate = "[" + exact(-1 + 3 * e) + ", " + exact(0.5) + ", " + exact(-e) + "]";
        const Scene expected =
            loadScene(dir.write("s.scene.json", ballScene(R"("translate": )" + translate)));
        const Scene at = d->at(f);
        expectSameScene(at, expected);
        EXPECT_EQ(at.frame, f);
        EXPECT_EQ(at.description, d);
    }
}

TEST(SceneDescription, RotationsInterpolateEulerAnglesPerComponent) {
    // A turntable, 0 → 360° about Y over frames 1–5: per-component Euler angles (Blender's
    // default) turn it a whole revolution; a quaternion slerp would not move at all.
    TempDir dir;
    const auto d = loadSceneDescription(dir.write("spin.scene.json", ballScene(R"(
        "translate": [1, 0.5, 0],
        "keyframes": [ { "frame": 1, "rotate_deg": [0, 0, 0] }, { "frame": 5, "rotate_deg": [0, 360, 0] } ])")));
    const Bounds b1 = d->at(1).bounds(), b3 = d->at(3).bounds();
    // The ball spins about its own centre, so its bounds stay; a vertex moves around it.
    EXPECT_NEAR(b1.centre().x, b3.centre().x, 1e-4f);
    const Scene s1 = d->at(1), s2 = d->at(2), s3 = d->at(3), s5 = d->at(5);
    const uint32_t v = 5;  // a vertex off the axis
    const Vec3 c(1, 0.5f, 0);
    const Vec3 p1 = s1.positions[v] - c, p2 = s2.positions[v] - c, p3 = s3.positions[v] - c,
               p5 = s5.positions[v] - c;
    ASSERT_GT(glm::length(Vec2(p1.x, p1.z)), 0.1f);
    // Frame 2 is 90° about Y (x → −z, z → x), frame 3 is 180°, frame 5 is back where it began.
    EXPECT_NEAR(p2.x, p1.z, 1e-5f);
    EXPECT_NEAR(p2.z, -p1.x, 1e-5f);
    EXPECT_NEAR(p3.x, -p1.x, 1e-5f);
    EXPECT_NEAR(p3.z, -p1.z, 1e-5f);
    EXPECT_NEAR(p5.x, p1.x, 1e-5f);
    EXPECT_NEAR(p5.z, p1.z, 1e-5f);
}

TEST(SceneDescription, CameraKeyframes) {
    TempDir dir;
    const auto d =
        loadSceneDescription(dir.write("cam.scene.json", ballScene(R"("translate": [0, 0.5, 0])", 2, R"(
        "camera": { "target": [0, 0.5, 0], "width": 20, "height": 10, "interp": "step",
                    "keyframes": [ { "frame": 0, "eye": [0, 1.5, 5], "fov_y_deg": 30 },
                                   { "frame": 4, "eye": [4, 1.5, 3], "interp": "linear" },
                                   { "frame": 8, "eye": [4, 3.5, 3], "fov_y_deg": 50 } ] })")));
    EXPECT_EQ(d->keyRange(), (KeyRange{0, 8}));
    // eye: step 0 → 4, linear 4 → 8. fov: keys at 0 and 8 only, stepping (frame 0's interp).
    EXPECT_EQ(d->cameraAt(3).eye, Vec3(0, 1.5f, 5));
    EXPECT_EQ(d->cameraAt(4).eye, Vec3(4, 1.5f, 3));
    EXPECT_EQ(d->cameraAt(6).eye, Vec3(4, 2.5f, 3));
    EXPECT_EQ(d->cameraAt(7).fovYDeg, 30.0f);
    EXPECT_EQ(d->cameraAt(8).fovYDeg, 50.0f);
    EXPECT_EQ(d->cameraAt(8).up, Vec3(0, 1, 0));
    EXPECT_EQ(d->cameraAt(8).width, 20);
    // The geometry does not move, the camera does: hashes follow the camera.
    EXPECT_EQ(d->at(1).contentHash(), d->at(3).contentHash());
    EXPECT_NE(d->at(3).contentHash(), d->at(4).contentHash());
    EXPECT_EQ(d->at(1).positions, d->at(8).positions);
}

TEST(SceneDescription, ContentHashesAreEqualExactlyWhereFramesLookTheSame) {
    TempDir dir;
    const auto still =
        loadSceneDescription(dir.write("still.scene.json", ballScene(R"("translate": [0, 0.5, 0])")));
    EXPECT_FALSE(still->animated());
    EXPECT_FALSE(still->keyRange());
    for (int f : {-5, 2, 48, 100000}) EXPECT_EQ(still->at(f).contentHash(), still->at(1).contentHash()) << f;

    const auto hop = loadSceneDescription(dir.write("hop.scene.json", ballScene(R"(
        "keyframes": [ { "frame": 1, "translate": [0, 0.5, 0], "interp": "step" },
                       { "frame": 4, "translate": [0, 1.5, 0] },
                       { "frame": 6, "translate": [0, 0.5, 0] } ])")));
    EXPECT_TRUE(hop->animated());
    const uint64_t h1 = hop->at(1).contentHash();
    EXPECT_EQ(hop->at(0).contentHash(), h1);  // held before the first key
    EXPECT_EQ(hop->at(3).contentHash(), h1);  // step holds frame 1's value
    EXPECT_NE(hop->at(4).contentHash(), h1);  // jumped
    EXPECT_NE(hop->at(5).contentHash(), hop->at(4).contentHash());
    EXPECT_EQ(hop->at(6).contentHash(), h1);   // back on the ground: the same scene as frame 1
    EXPECT_EQ(hop->at(60).contentHash(), h1);  // held after the last key
    EXPECT_EQ(hop->at(1).contentHash(), still->at(1).contentHash());

    // Keys that never change a value are not an animation.
    const auto flat = loadSceneDescription(dir.write("flat.scene.json", ballScene(R"(
        "keyframes": [ { "frame": 1, "translate": [0, 0.5, 0] }, { "frame": 10, "translate": [0, 0.5, 0] } ])")));
    EXPECT_FALSE(flat->animated());
    EXPECT_EQ(flat->keyRange(), (KeyRange{1, 10}));
    EXPECT_EQ(flat->at(5).contentHash(), still->at(5).contentHash());
}

TEST(SceneDescription, VersionOneFilesLoadAsTheyAlwaysDid) {
    TempDir dir;
    const std::string transform =
        R"("scale": [1, 2, 1], "rotate_deg": [10, 20, 30], "translate": [0.25, 1, -0.5])";
    const Scene v1 = loadScene(dir.write("v1.scene.json", ballScene(transform, 1)));
    // The same file as version 2, at any frame.
    const Scene v2 = loadScene(dir.write("v2.scene.json", ballScene(transform, 2)), 37);
    expectSameScene(v1, v2);
    // And the scene built in code, as version 1 built it.
    Scene built;
    Material ball;
    ball.kd = Rgb(0.4f);
    ball.ks = Rgb(0.3f);
    ball.exponent = 20;
    addShape(built, "ball", makeSphere(0.5f, 12),
             composeTransform(Vec3(1, 2, 1), Vec3(10, 20, 30), Vec3(0.25f, 1, -0.5f)), ball);
    addShape(built, "ground", makePlane(6), glm::mat4(1.0f), Material{});
    built.camera = v1.camera;
    built.transport = v1.transport;
    expectSameScene(v1, built);
    EXPECT_EQ(v1.frame, kDefaultSceneFrame);
    ASSERT_TRUE(v1.description);
    EXPECT_EQ(v1.description->fileVersion(), 1);
    EXPECT_FALSE(v1.description->animated());
}

TEST(SceneDescription, MeshesAreReadOncePerFileNotPerFrame) {
    TempDir dir;
    // A tetrahedron, moved over frames 1–3.
    const std::string mesh =
        dir.write("tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    const auto d =
        loadSceneDescription(dir.write("m.scene.json", R"({ "format": "envylight-scene", "version": 2,
        "camera": { "eye": [0, 1, 5], "target": [0, 0, 0] },
        "objects": [ { "mesh": "tet.off", "fit": 1,
                       "transform": { "keyframes": [ { "frame": 1, "translate": [0, 0, 0] },
                                                     { "frame": 3, "translate": [2, 0, 0] } ] } } ] })"));
    EXPECT_FALSE(d->filesChanged());
    ASSERT_EQ(d->inputs().size(), 2u);  // the scene file and the mesh
    std::filesystem::remove(mesh);
    EXPECT_TRUE(d->filesChanged());
    // Every frame is still made from the mesh read at load.
    const Scene s1 = d->at(1), s3 = d->at(3);
    ASSERT_EQ(s3.positions.size(), 4u);
    for (size_t i = 0; i < 4; ++i)
        EXPECT_LT(glm::length(s3.positions[i] - (s1.positions[i] + Vec3(2, 0, 0))), 1e-6f);
    // Smooth normals are computed per frame in world space: a translation keeps them.
    for (size_t i = 0; i < 4; ++i) EXPECT_LT(glm::length(s3.normals[i] - s1.normals[i]), 1e-6f);
}

TEST(SceneDescription, ADescriptionNotOwnedBySharedPtrMakesScenesWithoutABackPointer) {
    CameraDescription cam;
    cam.eye.constant = glm::dvec3(0, 0, 4);
    cam.up.constant = glm::dvec3(0, 1, 0);
    cam.fovYDeg.constant = glm::dvec3(30, 0, 0);
    ObjectDescription o;
    o.name = "plane";
    o.mesh = std::make_shared<const ShapeMesh>(makePlane(1));
    o.hasTransform = true;
    o.rotateDeg.constant = glm::dvec3(90, 0, 0);
    const SceneDescription d("", 2, cam, TransportSettings{}, {o}, {});
    const Scene s = d.at(3);
    EXPECT_FALSE(s.description);
    EXPECT_EQ(s.triangles.size(), 2u);
    // An object with a curve that makes it flat is refused when the description is made.
    o.scale.curve = VecCurve({{1, glm::dvec3(1)}, {3, glm::dvec3(-1)}});
    o.where = "here";
    try {
        SceneDescription bad("", 2, cam, TransportSettings{}, {o}, {});
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "here: at frame 2: the scale is zero (the object would be flat)");
    }
}

}  // namespace
}  // namespace envy
