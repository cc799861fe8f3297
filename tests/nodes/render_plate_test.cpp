// The plate behind the scene (issue 11 item 4): at the pixels that miss the scene, the Render
// node's `background: light` and `background: sharp` plates and the exact render's plates
// (renderExact, drawSharpBackground: what `envylight render SCENE` writes) show the map at the
// same place, tested on asymmetric maps where a mirrored or transposed convention anywhere
// (the precompute's miss texel, the wavelet relight, the sharp lookups) would show.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/envmap/envmap_io.h"
#include "core/scene/scene_loader.h"
#include "core/transport/background.h"
#include "core/transport/render_exact.h"
#include "core/transport/transport_cache.h"
#include "nodes/evaluator.h"
#include "nodes/graph_file.h"

namespace envy::nodes {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A ball on a ground plane seen from low, looking up: most of the 24² image sees the map.
const char* kScene = R"({ "format": "envylight-scene", "version": 1,
  "camera": {"eye": [0, 0.5, 3], "target": [0.3, 1.0, 0], "fov_y_deg": 60, "width": 24, "height": 24},
  "objects": [{"name": "ball", "primitive": "sphere", "radius": 0.5, "segments": 16,
               "transform": {"translate": [0, 0.5, 0]}, "material": {"kd": 0.5}},
              {"name": "ground", "primitive": "plane", "size": 6}],
  "transport": {"light_face_res": 8, "samples_per_pixel": 4}})";

constexpr int kLight = 8, kEdit = 16;

class RenderPlate : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("envy-render-plate-" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_ / "cache");
        std::ofstream(dir_ / "s.scene.json") << kScene;
        scene_ = loadScene((dir_ / "s.scene.json").string());
        transport_ = TransportCache::openOrBuild(scene_, (dir_ / "cache").string());
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// Render(background) of \p map (written as a cube EXR, read at the edit resolution).
    ImageRgb renderNode(const CubeMap& map, const std::string& background) {
        writeEnvMap((dir_ / "map.exr").string(), map, EnvmapLayout::Cube);
        const json g = {{"format", "envylight-graph"},
                        {"version", kGraphVersion},
                        {"nodes",
                         {{{"id", "scene"}, {"type", "envy.Scene"}, {"params", {{"file", "s.scene.json"}, {"cache_dir", "cache"}}}},
                          {{"id", "env"}, {"type", "envy.EnvMap"}, {"params", {{"file", "map.exr"}, {"face_res", kEdit}}}},
                          {{"id", "render"}, {"type", "envy.Render"}, {"params", {{"terms", 6 * kLight * kLight}, {"background", background}}}}}},
                        {"connections",
                         {{{"from", "scene.scene"}, {"to", "render.scene"}}, {{"from", "env.envmap"}, {"to", "render.envmap"}}}}};
        Graph graph(builtinNodeRegistry(), parseGraph(g.dump(), "g.envy", dir_.string()));
        Evaluator ev;
        return valueAs<ImageValue>(ev.evaluate(graph.data(), "render", "image", 1))->image();
    }

    /// Pixels that miss the scene entirely.
    std::vector<uint32_t> missed() const {
        std::vector<uint32_t> out;
        for (uint32_t p = 0; p < transport_->pixelCount(); ++p)
            if (transport_->pixel(p).coverage == 0) out.push_back(p);
        return out;
    }

    fs::path dir_;
    Scene scene_;
    std::shared_ptr<const TransportCache> transport_;
};

TEST_F(RenderPlate, BothPlatesShowEachLightTexelWhereTheExactRenderDoes) {
    // A different colour in every light texel (no symmetry to hide a mirrored or transposed
    // lookup), each edit texel its light texel's.
    CubeMap light(kLight), map(kEdit);
    for (size_t j = 0; j < light.texelCount(); ++j)
        light[j] = Rgb(1.0f + float(j % 7), 1.0f + float((j * 5) % 11), 1.0f + float((j * 13) % 17));
    for (int f = 0; f < kFaceCount; ++f)
        for (int y = 0; y < kEdit; ++y)
            for (int x = 0; x < kEdit; ++x) map.at(Face(f), x, y) = light.at(Face(f), x / 2, y / 2);
    ImageRgb exactLight = renderExact(*transport_, map), exactSharp = exactLight;
    drawSharpBackground(exactSharp, *transport_, scene_.camera, map);
    const ImageRgb nodeLight = renderNode(map, "light"), nodeSharp = renderNode(map, "sharp");

    const std::vector<uint32_t> sky = missed();
    ASSERT_GT(sky.size(), 150u) << "the camera should see mostly sky";
    size_t inside = 0;
    for (uint32_t p : sky) {
        const int x = int(p % 24), y = int(p / 24);
        // Every ray through the pixel in one light texel j (corners: the rays form their
        // convex cone): the exact light plate is that texel's colour (to the transport
        // store's f16 rows, 2⁻¹¹).
        const size_t j = light.texelIndexOf(scene_.camera.rayDirection(float(x), float(y)));
        bool oneTexel = true;
        for (const auto& [u, v] : {std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}})
            oneTexel = oneTexel && light.texelIndexOf(scene_.camera.rayDirection(float(x + u), float(y + v))) == j;
        if (!oneTexel) continue;
        for (int c = 0; c < 3; ++c) {
            ASSERT_NEAR(exactLight.pixels[p][c], light[j][c], 1e-3f * light[j][c]) << "pixel " << x << "," << y;
            // The node's light plate, through the wavelet transport (f16 terms as well).
            ASSERT_NEAR(nodeLight.pixels[p][c], light[j][c], 2e-3f * light[j][c]) << "pixel " << x << "," << y;
            // The sharp plates: the map at its own resolution, equal to the node's.
            ASSERT_NEAR(nodeSharp.pixels[p][c], exactSharp.pixels[p][c], 1e-5f * exactSharp.pixels[p][c]);
        }
        // Where all the sharp plate's lookups fall inside texel j, it shows j's colour too.
        bool interior = true;
        std::array<uint32_t, 4> taps;
        std::array<float, 4> w;
        for (int v = 0; v < 3; ++v)
            for (int u = 0; u < 3; ++u) {
                map.bilinearTaps(scene_.camera.rayDirection(x + (u + 0.5f) / 3, y + (v + 0.5f) / 3), taps, w);
                for (int t = 0; t < 4; ++t)
                    interior = interior && (w[size_t(t)] == 0 || light.texelIndexOf(map.direction(taps[size_t(t)])) == j);
            }
        if (!interior) continue;
        ++inside;
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(exactSharp.pixels[p][c], light[j][c], 1e-5f * light[j][c]) << x << "," << y;
    }
    EXPECT_GT(inside, 20u) << "too few sky pixels well inside a light texel to compare";
}

TEST_F(RenderPlate, TheSharpPlateIsTheMapInTheViewDirection) {
    // A smooth map with a different slope along each axis: L(d) = 1 + 3·(d.x + 1) + 5·(d.y + 1)
    // + 7·(d.z + 1). Mirroring x (or swapping axes) would move the plate by ≥ 6·|d.x|.
    CubeMap map(kEdit);
    auto f = [](const Vec3& d) { return 1.0f + 3.0f * (d.x + 1) + 5.0f * (d.y + 1) + 7.0f * (d.z + 1); };
    for (size_t k = 0; k < map.texelCount(); ++k) map[k] = Rgb(f(map.direction(k)));
    const ImageRgb sharp = renderNode(map, "sharp"), light = renderNode(map, "light");
    double worstSharp = 0, worstLight = 0, spreadX = 0;
    for (uint32_t p : missed()) {
        const Vec3 d = transport_->pixel(p).viewDir;
        worstSharp = std::max(worstSharp, double(std::abs(sharp.pixels[p].r - f(d))));
        worstLight = std::max(worstLight, double(std::abs(light.pixels[p].r - f(d))));
        spreadX = std::max(spreadX, double(std::abs(d.x)));
    }
    ASSERT_GT(spreadX, 0.3) << "the sky pixels should look left and right";
    // Bilinear lookups at 16² per face and the 3×3 pixel box: well below the mirror's 6·|d.x|.
    EXPECT_LT(worstSharp, 0.15);
    // The light plate is the 8² box filter: the slope over half a texel (≈ 0.1 rad · |∇L| ≈ 9).
    EXPECT_LT(worstLight, 1.2);
    EXPECT_LT(worstLight, 6.0 * spreadX / 2);
}

}  // namespace
}  // namespace envy::nodes
