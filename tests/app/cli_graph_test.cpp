// `envylight render GRAPH.envy` and `envylight info GRAPH.envy` end to end, and the graphs
// shipped in graphs/: each loads, validates, and saves back to the very same bytes.
#include <gtest/gtest.h>
#include <stb/stb_image.h>

#include <cmath>
#include <filesystem>

#include "core/image/exr_io.h"
#include "core/scene/scene_loader.h"
#include "core/transport/transport_cache.h"
#include "nodes/graph_file.h"
#include "nodes/paths.h"
#include "tests/app/cli_test_util.h"

namespace envy::test {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::vector<std::string> shippedGraphs() {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(fs::path(ENVY_SOURCE_DIR) / "graphs"))
        if (e.path().extension() == ".envy") out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(ShippedGraphs, EveryGraphLoadsValidatesAndSavesBackByteIdentically) {
    const std::vector<std::string> graphs = shippedGraphs();
    // The demo and one graph per paper example (Fig. 1a, 1b, 1c, 4, 5).
    ASSERT_GE(graphs.size(), 6u);
    for (const std::string& path : graphs) {
        SCOPED_TRACE(path);
        const std::string text = readText(path);
        nodes::GraphData g;
        ASSERT_NO_THROW(g = nodes::loadGraph(path));
        EXPECT_FALSE(g.nodes.empty());
        // The text is what saveGraph writes (the files were made by it), and a save to another
        // folder loads back as the same graph: its paths re-expressed there resolve to the same files.
        EXPECT_EQ(nodes::graphToText(g, nodes::folderOf(path)), text) << "graphs/ files are written by saveGraph";
        const fs::path tmp = fs::temp_directory_path() / ("envy-graph-rt-" + std::to_string(::getpid()));
        fs::create_directories(tmp);
        const std::string copy = (tmp / fs::path(path).filename()).string();
        nodes::saveGraph(g, copy);
        const nodes::GraphData back = nodes::loadGraph(copy);
        EXPECT_EQ(nodes::graphToText(back, nodes::folderOf(path)), text);
        fs::remove_all(tmp);
        // Every input file the graph reads exists (the sample data may be absent: skip those).
        for (const auto& [id, n] : g.nodes)
            for (size_t i = 0; i < n->type->params.size(); ++i) {
                const nodes::ParamSpec& s = n->type->params[i];
                if (s.type != nodes::ParamType::Path || s.pathRole != nodes::PathRole::Input) continue;
                const std::string raw = std::get<std::string>(n->params[i].constant());
                if (raw.empty()) continue;
                const std::string file = nodes::resolvePath(g.baseDir, raw);
                if (contains(raw, "data/samples") && !fs::exists(ENVY_SAMPLES_DIR)) continue;
                EXPECT_TRUE(fs::exists(file)) << "node '" << id << "' reads " << file;
            }
    }
}

/// A 32×16 lat-long sky with a sun, written as an EXR; the scene of sphereOnPlaneObjects().
struct TinyInputs {
    explicit TinyInputs(const CliSandbox& box) {
        writeText(box.file("tiny.scene.json"), sceneJson(sphereOnPlaneObjects()));
        const Vec3 sun = glm::normalize(Vec3(-0.4f, 0.7f, 0.6f));
        writeExr(box.file("sky.exr"), latLongImage(16, [&](const Vec3& d) { return skyWithSun(d, sun); }),
                 EnvmapLayout::LatLong, ExrPixelType::Float);
    }
};

/// The tiny graph: the sky's exposure keyed 0 → 1 stop over frames 1–2, the map written and
/// rendered (EXR and PNG) per frame.
const char* kTinyGraph = R"({
  "format": "envylight-graph",
  "version": 1,
  "frames": {"start": 1, "end": 2},
  "nodes": [
    {"id": "env", "type": "envy.EnvMap", "params": {"file": "sky.exr", "face_res": 4},
     "keys": {"exposure": [{"frame": 1, "value": 0.0}, {"frame": 2, "value": 1.0}]}},
    {"id": "scene", "type": "envy.Scene", "params": {"file": "tiny.scene.json"}},
    {"id": "render", "type": "envy.Render", "params": {"terms": 96}},
    {"id": "write_env", "type": "envy.Write", "params": {"file": "out/env.####.exr", "height": 8}},
    {"id": "write_exr", "type": "envy.WriteImage", "params": {"file": "out/render.####.exr"}},
    {"id": "write_png", "type": "envy.WriteImage", "params": {"file": "out/render.####.png"}}
  ],
  "connections": [
    {"from": "env.envmap", "to": "write_env.envmap"},
    {"from": "scene.scene", "to": "render.scene"},
    {"from": "env.envmap", "to": "render.envmap"},
    {"from": "render.image", "to": "write_exr.image"},
    {"from": "render.image", "to": "write_png.image"}
  ]
})";

/// Every value of \p b is \p ratio times that of \p a (relative tolerance \p tol), and the
/// images are not black.
void expectScaled(const ImageRgb& a, const ImageRgb& b, float ratio, float tol) {
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    double sum = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const float x = a.pixels[i][c], y = b.pixels[i][c];
            sum += x;
            ASSERT_NEAR(y, ratio * x, tol * std::max(1e-6f, std::fabs(ratio * x))) << "value " << i << "." << c;
        }
    EXPECT_GT(sum, 0.0);
}

TEST(CliGraphRender, KeyframedExposureWritesOneFilePerFrameAsTheKeysSay) {
    CliSandbox box;
    TinyInputs inputs(box);
    writeText(box.file("tiny.envy"), kTinyGraph);
    const CliRun r = box.run({"render", "tiny.envy", "--frames", "1-2"});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "frame 1 (1/2)")) << r.describe();
    EXPECT_TRUE(contains(r.out, "frame 2 (2/2)")) << r.describe();
    EXPECT_TRUE(contains(r.out, "env.0002.exr")) << r.describe();
    for (const char* f : {"out/env.0001.exr", "out/env.0002.exr", "out/render.0001.exr", "out/render.0002.exr",
                          "out/render.0001.png", "out/render.0002.png"})
        EXPECT_TRUE(fs::exists(box.file(f))) << f << "\n" << r.describe();
    // Exposure 1 stop doubles the map exactly, and the render, linear in the light, doubles too.
    const ImageRgb e1 = readExr(box.file("out/env.0001.exr")), e2 = readExr(box.file("out/env.0002.exr"));
    EXPECT_EQ(e1.width, 16);
    EXPECT_EQ(e1.height, 8);
    expectScaled(e1, e2, 2.0f, 1e-6f);
    expectScaled(readExr(box.file("out/render.0001.exr")), readExr(box.file("out/render.0002.exr")), 2.0f, 1e-4f);
    // The PNGs are real 16×16 images, and the brighter frame is brighter.
    int w = 0, h = 0, n = 0;
    unsigned char* p1 = stbi_load(box.file("out/render.0001.png").c_str(), &w, &h, &n, 3);
    ASSERT_NE(p1, nullptr);
    EXPECT_EQ(w, 16);
    EXPECT_EQ(h, 16);
    unsigned char* p2 = stbi_load(box.file("out/render.0002.png").c_str(), &w, &h, &n, 3);
    ASSERT_NE(p2, nullptr);
    long s1 = 0, s2 = 0;
    for (int i = 0; i < 16 * 16 * 3; ++i) s1 += p1[i], s2 += p2[i];
    EXPECT_GT(s2, s1);
    stbi_image_free(p1);
    stbi_image_free(p2);
}

TEST(CliGraphRender, OutMovesRelativeWritesAndNodeSelectsWriters) {
    CliSandbox box;
    TinyInputs inputs(box);
    writeText(box.file("tiny.envy"), kTinyGraph);
    const CliRun r = box.run({"render", "tiny.envy", "--frames", "2", "--node", "write_env", "--out", "elsewhere"});
    expectSuccess(r);
    EXPECT_TRUE(fs::exists(box.file("elsewhere/out/env.0002.exr"))) << r.describe();
    EXPECT_FALSE(fs::exists(box.file("out/env.0002.exr")));
    EXPECT_FALSE(fs::exists(box.file("elsewhere/out/env.0001.exr"))) << "--frames 2 renders frame 2 only";
    EXPECT_FALSE(fs::exists(box.file("elsewhere/out/render.0002.exr"))) << "--node names the only node evaluated";
    expectUserError(box.run({"render", "tiny.envy", "--node", "write_ev"}), {"tiny.envy", "no node 'write_ev'", "write_env"});
    expectUserError(box.run({"render", "tiny.envy", "--frames", "3-1"}), {"--frames", "ends before it starts"});
    // Frames a loop would overflow on are refused before anything runs (issue 12).
    expectUserError(box.run({"render", "tiny.envy", "--frames", "2147483646-2147483647"}, 20),
                    {"--frames: frame 2147483646 is out of range"});
}

TEST(CliGraphRender, AFailingNodeIsNamedAndTheRestIsStillWritten) {
    CliSandbox box;
    TinyInputs inputs(box);
    writeText(box.file("broken.envy"), R"({
  "format": "envylight-graph", "version": 1,
  "nodes": [
    {"id": "good", "type": "envy.EnvMap", "params": {"file": "sky.exr", "face_res": 4}},
    {"id": "missing", "type": "envy.EnvMap", "params": {"file": "no-such-map.exr"}},
    {"id": "write_good", "type": "envy.Write", "params": {"file": "good.####.exr"}},
    {"id": "write_bad", "type": "envy.Write", "params": {"file": "bad.####.exr"}}
  ],
  "connections": [
    {"from": "good.envmap", "to": "write_good.envmap"},
    {"from": "missing.envmap", "to": "write_bad.envmap"}
  ]
})");
    const CliRun r = box.run({"render", "broken.envy"});
    expectUserError(r, {"broken.envy: node 'missing':", "no-such-map.exr"});
    EXPECT_TRUE(fs::exists(box.file("good.0001.exr"))) << r.describe();
    EXPECT_FALSE(fs::exists(box.file("bad.0001.exr")));
    EXPECT_TRUE(contains(r.out, "failed: write_bad")) << r.describe();
}

TEST(CliGraphInfo, ListsNodesKeyframedParametersConnectionsAndFrames) {
    CliSandbox box;
    TinyInputs inputs(box);
    writeText(box.file("tiny.envy"), kTinyGraph);
    const CliRun r = box.run({"info", "tiny.envy"});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "frames:      1-2 (2 frames)")) << r.describe();
    EXPECT_TRUE(contains(r.out, "nodes:       6")) << r.describe();
    EXPECT_TRUE(contains(r.out, "keyed: exposure [1: 0")) << r.describe();
    EXPECT_TRUE(contains(r.out, "2: 1]")) << r.describe();
    EXPECT_TRUE(contains(r.out, "env.envmap -> write_env.envmap")) << r.describe();
    EXPECT_TRUE(contains(r.out, "connections: 5")) << r.describe();
    EXPECT_TRUE(contains(r.out, "problems:    none")) << r.describe();
    // Constant parameters are not listed as keyed.
    const size_t renderLine = r.out.find("    render ");
    ASSERT_NE(renderLine, std::string::npos) << r.describe();
    EXPECT_FALSE(contains(r.out.substr(renderLine, r.out.find('\n', renderLine) - renderLine), "keyed"));
    // Listed as data flows, not by id: the scene before the render it feeds.
    const size_t sceneLine = r.out.find("    scene ");
    ASSERT_NE(sceneLine, std::string::npos) << r.describe();
    EXPECT_LT(sceneLine, renderLine) << r.describe();
}

TEST(CliGraphInfo, ReportsEveryValidationProblemAndExits2) {
    CliSandbox box;
    writeText(box.file("bad.envy"), R"({
  "format": "envylight-graph", "version": 1,
  "nodes": [
    {"id": "env", "type": "envy.EnvMap", "params": {"exposre": 1.0}},
    {"id": "m", "type": "envy.Mrge"}
  ]
})");
    const CliRun r = box.run({"info", "bad.envy"});
    expectUserError(r, {"bad.envy", "2 problems"});
    EXPECT_TRUE(contains(r.out, "unknown parameter 'exposre'")) << r.describe();
    EXPECT_TRUE(contains(r.out, "did you mean 'envy.Merge'")) << r.describe();
    EXPECT_TRUE(contains(r.out, "    env ")) << "the nodes are still listed\n" << r.describe();
}

TEST(CliGraphRender, WriteImageRefusesOtherFormatsAndUnknownViewsNamingTheNode) {
    CliSandbox box;
    TinyInputs inputs(box);
    std::string g = kTinyGraph;
    g.replace(g.find("out/render.####.png"), std::string("out/render.####.png").size(), "out/render.####.jpg");
    writeText(box.file("jpg.envy"), g);
    CliRun r = box.run({"render", "jpg.envy", "--node", "write_png"});
    // Refused when the graph is validated, before anything runs.
    expectUserError(r, {"jpg.envy:12:71: /nodes/5/params/file: node 'write_png': parameter 'file': "
                        "'out/render.####.jpg' must end in .exr or .png"});
    g = kTinyGraph;
    g.replace(g.find(R"("out/render.####.png"})"), std::string(R"("out/render.####.png"})").size(),
              R"("out/render.####.png", "view": "NoSuchView"})");
    writeText(box.file("view.envy"), g);
    r = box.run({"render", "view.envy", "--node", "write_png"});
    expectUserError(r, {"view.envy: node 'write_png':", "NoSuchView"});
    EXPECT_FALSE(fs::exists(box.file("out/render.0001.png")));
}

// The real demo (graphs/demo.envy) end to end, only where its transport is already cached
// (precomputing it takes about a minute): every frame is written, the keyframed edits make
// the frames differ, and the edited maps differ from the input.
TEST(CliGraphRender, TheDemoGraphWithAnExistingCache) {
    if (!fs::exists(fs::path(ENVY_SAMPLES_DIR) / "hdri" / "sunset.exr")) GTEST_SKIP() << "no sample data in " << ENVY_SAMPLES_DIR;
    const std::string graph = std::string(ENVY_SOURCE_DIR) + "/graphs/demo.envy";
    const std::string cacheDir = TransportCache::defaultCacheDir();
    const Scene scene = loadScene(std::string(ENVY_SOURCE_DIR) + "/graphs/scenes/bunny-sunset.scene.json");
    if (!fs::exists(fs::path(cacheDir) / TransportCache::fileNameFor(TransportCache::keyFor(scene))))
        GTEST_SKIP() << "the bunny's transport is not cached in " << cacheDir << " (run the demo once)";
    CliSandbox box;
    // The writers' paths are "../out/demo/…": under --out DIR/x they land in DIR/out/demo.
    const CliRun r = box.run({"render", graph, "--out", box.file("x"), "--cache", cacheDir}, 120);
    expectSuccess(r);
    const std::string dir = box.file("out/demo/");
    for (int f = 1; f <= 3; ++f)
        for (const char* name : {"demo-env.000", "demo-preview.000"})
            EXPECT_TRUE(fs::exists(dir + name + std::to_string(f) + (name[5] == 'e' ? ".exr" : ".png"))) << name << f;
    const ImageRgb e1 = readExr(dir + "demo-env.0001.exr"), e3 = readExr(dir + "demo-env.0003.exr");
    ASSERT_EQ(e1.pixels.size(), e3.pixels.size());
    double change = 0;
    for (size_t i = 0; i < e1.pixels.size(); ++i) change += glm::length(e3.pixels[i] - e1.pixels[i]);
    EXPECT_GT(change, 1e-3 * double(e1.pixels.size())) << "the contrast and tint keys change the map between frames";
    EXPECT_NE(readText(dir + "demo-preview.0001.png"), readText(dir + "original.png")) << "the edits change the render";
}

}  // namespace
}  // namespace envy::test
