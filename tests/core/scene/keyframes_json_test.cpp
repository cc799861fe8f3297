// Keyframes in scene files (format version 2): every mistake a hand-written file can make is
// reported at its JSON path with a message saying what is wrong, and version upgrades.
#include "core/scene/keyframes_json.h"

#include <gtest/gtest.h>

#include "core/scene/scene_loader.h"
#include "core/util/error.h"
#include "test_util.h"

namespace envy {
namespace {

using test::TempDir;

/// A version-2 scene: \p camera is the body of the camera object, \p transform that of the
/// ball's transform.
std::string scene(const std::string& camera, const std::string& transform = R"("translate": [0, 0.5, 0])",
                  int version = 2) {
    return R"({ "format": "envylight-scene", "version": )" + std::to_string(version) + R"(,
  "camera": { )" +
           camera + R"(, "width": 16, "height": 12 },
  "objects": [ { "name": "ball", "primitive": "sphere", "radius": 0.5, "segments": 8,
                 "transform": { )" +
           transform + R"( } },
               { "name": "ground", "primitive": "plane", "size": 4 } ] })";
}

const std::string kCam = R"("eye": [0, 1, 4], "target": [0, 0.5, 0])";

/// The message loading \p text throws, the file's path replaced by "S".
std::string loadError(const TempDir& dir, const std::string& text) {
    const std::string path = dir.write("s.scene.json", text);
    std::string m = test::errorOf(dir, [&] { loadScene(path); });
    for (size_t p; (p = m.find("D/s.scene.json")) != std::string::npos;) m.replace(p, 14, "S");
    return test::withoutLineColumn(m);
}

TEST(SceneKeyframes, OrderAndFrameErrors) {
    TempDir dir;
    auto t = [&](const std::string& keys) { return loadError(dir, scene(kCam, R"("keyframes": )" + keys)); };
    EXPECT_EQ(
        t(R"([{"frame": 5, "translate": [0, 0.5, 0]}, {"frame": 2, "translate": [1, 0.5, 0]}])"),
        "S: /objects/0/transform/keyframes/1/frame: keys must be in increasing frame order (frame 2 after "
        "frame 5)");
    EXPECT_EQ(t(R"([{"frame": 3, "translate": [0, 0.5, 0]}, {"frame": 3, "scale": 2}])"),
              "S: /objects/0/transform/keyframes/1/frame: two keys on frame 3 (also "
              "/objects/0/transform/keyframes/0)");
    EXPECT_EQ(t(R"([{"frame": 1.5, "translate": [0, 0.5, 0]}])"),
              "S: /objects/0/transform/keyframes/0/frame: expected an integer, found the number 1.5");
    EXPECT_EQ(t(R"([{"translate": [0, 0.5, 0]}])"),
              "S: /objects/0/transform/keyframes/0: missing required key 'frame'");
    EXPECT_EQ(
        t(R"([{"frame": 200000000, "translate": [0, 0.5, 0]}])"),
        "S: /objects/0/transform/keyframes/0/frame: frame 200000000 is out of range (frames are between "
        "-100000000 and 100000000)");
    EXPECT_EQ(t("[]"), "S: /objects/0/transform/keyframes: expected at least 1 element, found 0");
    EXPECT_EQ(t(R"({"frame": 1})"), "S: /objects/0/transform/keyframes: expected an array, found an object");
    EXPECT_EQ(t(R"([[1, 0, 0.5, 0]])"),
              "S: /objects/0/transform/keyframes/0: expected a key object ({\"frame\": 1, ...}), found an "
              "array of 4");
    // A frame written 3.0 is the integer 3, as everywhere in the format.
    EXPECT_EQ(t(R"([{"frame": 3.0, "translate": [0, 0.5, 0]}])"), "no error");
}

TEST(SceneKeyframes, InterpolationErrors) {
    TempDir dir;
    const std::string two =
        R"("keyframes": [{"frame": 1, "translate": [0, 0.5, 0]}, {"frame": 9, "translate": [1, 0.5, 0]}])";
    EXPECT_EQ(loadError(dir, scene(kCam, two + R"(, "interp": "smoth")")),
              "S: /objects/0/transform/interp: expected \"linear\", \"smooth\" or \"step\", found the string "
              "\"smoth\"; did you mean 'smooth'?");
    EXPECT_EQ(loadError(dir, scene(kCam, two + R"(, "interp": "bezier")")),
              "S: /objects/0/transform/interp: expected \"linear\", \"smooth\" or \"step\", found the string "
              "\"bezier\"; did you mean 'smooth'?");
    EXPECT_EQ(
        loadError(
            dir,
            scene(kCam, R"("keyframes": [{"frame": 1, "translate": [0, 0.5, 0], "interp": "constant"}])")),
        "S: /objects/0/transform/keyframes/0/interp: expected \"linear\", \"smooth\" or \"step\", found the "
        "string \"constant\"; did you mean 'step'?");
    EXPECT_EQ(
        loadError(dir, scene(kCam, R"("keyframes": [{"frame": 1, "translate": [0, 0.5, 0], "interp": 2}])")),
        "S: /objects/0/transform/keyframes/0/interp: expected \"linear\", \"smooth\" or \"step\", found the "
        "number 2");
    EXPECT_EQ(
        loadError(dir, scene(kCam, R"("translate": [0, 0.5, 0], "interp": "step")")),
        "S: /objects/0/transform/interp: sets how keyframes interpolate, but there are no \"keyframes\"");
}

TEST(SceneKeyframes, KeyContentErrors) {
    TempDir dir;
    auto t = [&](const std::string& key) {
        return loadError(dir, scene(kCam, R"("keyframes": [)" + key + "]"));
    };
    EXPECT_EQ(t(R"({"frame": 1, "translat": [0, 0.5, 0]})"),
              "S: /objects/0/transform/keyframes/0/translat: unknown key (did you mean 'translate'?)");
    EXPECT_EQ(t(R"({"frame": 1, "rotate": [0, 90, 0]})"),
              "S: /objects/0/transform/keyframes/0/rotate: unknown key (did you mean 'rotate_deg'?)");
    EXPECT_EQ(t(R"({"frame": 1})"),
              "S: /objects/0/transform/keyframes/0: the key sets nothing (it needs at least one of 'scale', "
              "'rotate_deg', 'translate')");
    EXPECT_EQ(t(R"({"frame": 1, "scale": [1, 0, 1]})"),
              "S: /objects/0/transform/keyframes/0/scale: scale must not be zero (the object would be flat)");
    EXPECT_EQ(t(R"({"frame": 1, "translate": [0, 0.5]})"),
              "S: /objects/0/transform/keyframes/0/translate: expected an array of three numbers, found an "
              "array of 2");
    // The ball's static "translate" is given by scene() too: one place per value.
    EXPECT_EQ(
        loadError(
            dir, scene(kCam,
                       R"("translate": [0, 0.5, 0], "keyframes": [{"frame": 1, "translate": [1, 0.5, 0]}])")),
        "S: /objects/0/transform/translate: 'translate' is also keyframed "
        "(/objects/0/transform/keyframes/0/translate): give it either here or in the keys, not both");

    auto cam = [&](const std::string& keys) {
        return loadError(dir, scene(R"("target": [0, 0.5, 0], "keyframes": )" + keys));
    };
    EXPECT_EQ(cam(R"([{"frame": 1, "eye": [0, 1, 4], "width": 32}])"),
              "S: /camera/keyframes/0/width: cannot be keyframed: the image size is fixed (a transport has "
              "one size)");
    EXPECT_EQ(cam(R"([{"frame": 1, "eye": [0, 1, 4], "fov_y_deg": 200}])"),
              "S: /camera/keyframes/0/fov_y_deg: must be between 0.1 and 179, found 200");
    EXPECT_EQ(cam(R"([{"frame": 1, "fov_y_deg": 40}])"), "S: /camera: missing required key 'eye'");
    EXPECT_EQ(cam(R"([{"frame": 1, "eye": [0, 1, 4], "fov": 40}])"),
              "S: /camera/keyframes/0/fov: unknown key (did you mean 'fov_y_deg'?)");
    EXPECT_EQ(
        loadError(dir, scene(kCam + R"(, "keyframes": [{"frame": 1, "eye": [0, 2, 4]}])")),
        "S: /camera/eye: 'eye' is also keyframed (/camera/keyframes/0/eye): give it either here or in the "
        "keys, not both");
    EXPECT_EQ(loadError(dir, scene(R"("eye": [0, 1, 4], "target": [0, 0.5, 0], "keyframe": [])")),
              "S: /camera/keyframe: unknown key (did you mean 'keyframes'?)");
}

TEST(SceneKeyframes, AnimationsThatDegenerateBetweenKeysNameTheFrame) {
    TempDir dir;
    // Scale 1 → −1 over frames 1–3 (a mirror flip) is zero at frame 2.
    EXPECT_EQ(
        loadError(
            dir,
            scene(
                kCam,
                R"("translate": [0, 0.5, 0], "keyframes": [{"frame": 1, "scale": 1}, {"frame": 3, "scale": -1}])")),
        "S: /objects/0/transform/keyframes: at frame 2: the scale is zero (the object would be flat)");
    // The eye passes over the target: looking straight down, the up vector is along the view.
    EXPECT_EQ(
        loadError(
            dir,
            scene(
                R"("target": [0, 0, 0], "keyframes": [{"frame": 1, "eye": [-2, 3, 0]}, {"frame": 5, "eye": [2, 3, 0]}])")),
        "S: /camera/keyframes: at frame 3: the up vector is parallel to the viewing direction");
    EXPECT_EQ(
        loadError(
            dir,
            scene(
                R"("target": [0, 0, 0], "keyframes": [{"frame": 1, "eye": [0, 0, 4]}, {"frame": 3, "eye": [0, 0, -4]}])")),
        "S: /camera/keyframes: at frame 2: the camera target coincides with its eye");
    // Static cameras keep version 1's messages.
    EXPECT_EQ(loadError(dir, scene(R"("eye": [0, 3, 0], "target": [0, 0, 0])")),
              "S: /camera: the up vector is parallel to the viewing direction");
}

TEST(SceneKeyframes, VersionsAndUpgrades) {
    TempDir dir;
    // Keyframes are a version-2 feature: a file that says version 1 was written without them.
    EXPECT_EQ(
        loadError(dir, scene(kCam, R"("keyframes": [{"frame": 1, "translate": [0, 0.5, 0]}])", 1)),
        "S: /objects/0/transform/keyframes: keyframes need version 2 of the format: set \"version\": 2");
    EXPECT_EQ(loadError(dir, scene(kCam + R"(, "interp": "smooth")", R"("translate": [0, 0.5, 0])", 1)),
              "S: /camera/interp: keyframes need version 2 of the format: set \"version\": 2");
    EXPECT_EQ(
        loadError(dir, scene(kCam, R"("translate": [0, 0.5, 0])", 3)),
        "S: /version: the file is version 3, newer than this program, which reads up to version 2; update "
        "envyLight to load it");
    // Both versions load, and say which they were written in.
    const auto v1 =
        loadSceneDescription(dir.write("v1.scene.json", scene(kCam, R"("translate": [0, 0.5, 0])", 1)));
    const auto v2 =
        loadSceneDescription(dir.write("v2.scene.json", scene(kCam, R"("translate": [0, 0.5, 0])", 2)));
    EXPECT_EQ(v1->fileVersion(), 1);
    EXPECT_EQ(v2->fileVersion(), 2);
    EXPECT_EQ(kSceneFormatVersion, 2);
}

}  // namespace
}  // namespace envy
