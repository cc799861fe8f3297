#pragma once
/// \file The tiny graph the shell tests open (tests/nodes/tiny_scene.h): EnvMap and Scene →
/// Select → Brightness (a colour) → Render, in a folder of its own.
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/nodes/tiny_scene.h"

namespace envy::gui::testing {

/// Writes the tiny scene, sky and `graph.envy` into \p dir (created).
inline void writeTinyGuiGraph(const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir / "cache");
    nodes::testing::writeTinySceneAndSky(dir);
    const nlohmann::json g = {
        {"format", "envylight-graph"},
        {"version", 1},
        {"frames", {{"start", 1}, {"end", 3}}},
        {"nodes",
         {{{"id", "scene"}, {"type", "envy.Scene"}, {"position", {0, 200}}, {"params", {{"file", "tiny.scene.json"}, {"cache_dir", "cache"}}}},
          {{"id", "env"}, {"type", "envy.EnvMap"}, {"position", {0, 0}}, {"params", {{"file", "sky.exr"}, {"face_res", 8}}}},
          {{"id", "sel"}, {"type", "envy.Select"}, {"position", {200, 0}},
           {"params", {{"strokes", nodes::testing::tinyShadowStrokes(dir)}, {"kind", "shadow"}}}},
          {{"id", "tint"}, {"type", "envy.Brightness"}, {"position", {400, 0}}, {"params", {{"tint", {1.0, 0.5, 0.25}}}}},
          {{"id", "render"}, {"type", "envy.Render"}, {"position", {600, 100}}, {"params", {{"terms", 96}}}}}},
        {"connections",
         {{{"from", "env.envmap"}, {"to", "sel.envmap"}},
          {{"from", "scene.scene"}, {"to", "sel.scene"}},
          {{"from", "sel.layers"}, {"to", "tint.layers"}},
          {{"from", "scene.scene"}, {"to", "render.scene"}},
          {{"from", "tint.layers"}, {"to", "render.layers"}}}}};
    std::ofstream(dir / "graph.envy") << g.dump(2);
}

}  // namespace envy::gui::testing
