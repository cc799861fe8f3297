#pragma once
/// \file The tiny scene the scene-reading node tests share: a sphere over a plane, 24²
/// pixels, a 6·4² light, under a sky of 0.125 with a sun cap of 25° at 8, and strokes with
/// the in stroke on the sphere's shadow and the out stroke on lit ground.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/envmap/envmap_io.h"
#include "core/scene/scene_loader.h"

namespace envy::nodes::testing {

inline const Vec3 kTinySun = glm::normalize(Vec3(0.5f, 1.0f, 0.0f));

/// Writes `tiny.scene.json` and `sky.exr` into \p dir.
inline void writeTinySceneAndSky(const std::filesystem::path& dir) {
    std::ofstream(dir / "tiny.scene.json") << R"({
      "format": "envylight-scene", "version": 1,
      "camera": {"eye": [0, 3, 3], "target": [0, 0, 0], "fov_y_deg": 50, "width": 24, "height": 24},
      "objects": [{"name": "ball", "primitive": "sphere", "radius": 0.5, "segments": 24,
                   "transform": {"translate": [0, 0.8, 0]}, "material": {"kd": 0.5}},
                  {"name": "ground", "primitive": "plane", "size": 6, "material": {"kd": 0.5}}],
      "transport": {"light_face_res": 4, "samples_per_pixel": 1}})";
    CubeMap env(8, Rgb(0.125f));
    for (size_t k = 0; k < env.texelCount(); ++k)
        if (glm::dot(env.direction(k), kTinySun) > std::cos(glm::radians(25.0f))) env[k] = Rgb(8.0f);
    writeEnvMap((dir / "sky.exr").string(), env, EnvmapLayout::Cube);
}

/// The image pixel world point \p p projects to in the tiny scene of \p dir, as a JSON [x, y].
inline nlohmann::json tinyPixelOf(const std::filesystem::path& dir, const Vec3& p) {
    const Scene scene = loadScene((dir / "tiny.scene.json").string());
    Vec2 px;
    EXPECT_TRUE(scene.camera.project(p, &px));
    return nlohmann::json::array({px.x, px.y});
}

/// The world point on the out stroke (lit ground, seeing the sun).
inline const Vec3 kTinyLitGround{1.4f, 0, 0.9f};

/// In on the sphere's shadow, out on lit ground, radius 1.5.
inline nlohmann::json tinyShadowStrokes(const std::filesystem::path& dir) {
    const Vec3 centre(0, 0.8f, 0);
    const Vec3 shadow = centre - kTinySun * (centre.y / kTinySun.y);
    return {{"in", {{{"points", {tinyPixelOf(dir, shadow)}}, {"radius", 1.5}}}},
            {"out", {{{"points", {tinyPixelOf(dir, kTinyLitGround)}}, {"radius", 1.5}}}}};
}

}  // namespace envy::nodes::testing
