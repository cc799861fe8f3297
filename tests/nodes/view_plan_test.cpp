// What the split viewer evaluates (nodes/view_plan.h) and the hover query of a rendered
// pixel (nodes/pixel_query.h), end to end on the tiny scene.
#include "nodes/view_plan.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/edit/strokes.h"
#include "core/edit/translate.h"
#include "core/scene/raytracer.h"
#include "core/scene/scene_loader.h"
#include "core/transport/pixel_lighting.h"
#include "core/transport/render_exact.h"
#include "core/transport/transport_cache.h"
#include "nodes/evaluator.h"
#include "nodes/graph_file.h"
#include "nodes/map_view.h"
#include "nodes/pixel_query.h"
#include "tiny_scene.h"

namespace envy::nodes {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class ViewPlanTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("envy-view-plan-" + std::to_string(::getpid()));
        fs::create_directories(dir_ / "cache");
        testing::writeTinySceneAndSky(dir_);
        json g = {{"format", "envylight-graph"},
                  {"version", 1},
                  {"nodes",
                   {{{"id", "scene"}, {"type", "envy.Scene"}, {"params", {{"file", "tiny.scene.json"}, {"cache_dir", "cache"}}}},
                    {{"id", "env"}, {"type", "envy.EnvMap"}, {"params", {{"file", "sky.exr"}, {"face_res", 8}}}},
                    {{"id", "sel"}, {"type", "envy.Select"}, {"params", {{"strokes", testing::tinyShadowStrokes(dir_)}, {"kind", "shadow"}}}},
                    {{"id", "bright"}, {"type", "envy.Brightness"}, {"params", {{"scale", 2.0}}}},
                    {{"id", "render"}, {"type", "envy.Render"}, {"params", {{"terms", 96}}}}}},
                  {"connections",
                   {{{"from", "env.envmap"}, {"to", "sel.envmap"}},
                    {{"from", "scene.scene"}, {"to", "sel.scene"}},
                    {{"from", "sel.layers"}, {"to", "bright.layers"}},
                    {{"from", "scene.scene"}, {"to", "render.scene"}},
                    {{"from", "bright.layers"}, {"to", "render.layers"}}}}};
        text_ = g.dump(2);
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    void SetUp() override { graph_ = std::make_unique<Graph>(builtinNodeRegistry(), parseGraph(text_, "g.envy", dir_.string())); }

    ImageRgb imageOf(const GraphData& g, const std::string& node) {
        return valueAs<ImageValue>(ev_.evaluate(g, node, "image", 1))->image();
    }
    std::string showOf(const GraphData& g, const std::string& node) {
        return std::get<std::string>(g.findNode(node)->param("show").constant());
    }

    static inline fs::path dir_;
    static inline std::string text_;
    std::unique_ptr<Graph> graph_;
    Evaluator ev_;
};

TEST_F(ViewPlanTest, ARenderIsShownWithTheLayerAskedAndTheModelIsUntouched) {
    const ViewPlan p = planView(graph_->snapshot(), "render", "", ImageLayer::Foreground);
    EXPECT_EQ(p.renderNode, "render");
    EXPECT_EQ(showOf(*p.graph, "render"), "foreground");
    EXPECT_EQ(showOf(graph_->data(), "render"), "sum");
    EXPECT_EQ(p.mapNode, "bright");
    EXPECT_EQ(p.mapOutput, "layers");
    EXPECT_EQ(p.deltaNode, "sel");
    // The same image as the user's own Render set to foreground: one render path.
    graph_->setParam("render", "show", std::string("foreground"));
    EXPECT_EQ(imageOf(*p.graph, "render").pixels, imageOf(graph_->data(), "render").pixels);
}

TEST_F(ViewPlanTest, LayersAndMapsAreLitByACopyOfTheRenderTheyFeed) {
    graph_->setParam("render", "terms", 64);
    const ViewPlan p = planView(graph_->snapshot(), "sel", "", ImageLayer::Background);
    EXPECT_EQ(p.mapNode, "sel");
    EXPECT_EQ(p.mapOutput, "layers");
    ASSERT_EQ(p.renderNode, viewerRenderId("sel"));
    EXPECT_FALSE(graph_->data().findNode(p.renderNode));  // only in the plan's snapshot
    const Node* r = p.graph->findNode(p.renderNode);
    EXPECT_EQ(std::get<int>(r->param("terms").constant()), 64);  // the template's settings
    EXPECT_EQ(showOf(*p.graph, p.renderNode), "background");
    EXPECT_EQ(p.graph->sourceOf({p.renderNode, "layers"})->str(), "sel.layers");
    EXPECT_EQ(p.graph->sourceOf({p.renderNode, "scene"})->str(), "scene.scene");
    // Equal to a Render the user would wire to sel with show = background.
    graph_->addNode("envy.Render", "mine");
    graph_->setParam("mine", "terms", 64);
    graph_->setParam("mine", "show", std::string("background"));
    graph_->connect({"scene", "scene"}, {"mine", "scene"});
    graph_->connect({"sel", "layers"}, {"mine", "layers"});
    EXPECT_EQ(imageOf(*p.graph, p.renderNode).pixels, imageOf(graph_->data(), "mine").pixels);

    // An EnvMap renders whole, whatever the layer, and says so.
    const ViewPlan e = planView(graph_->snapshot(), "env", "", ImageLayer::Foreground);
    EXPECT_EQ(e.mapNode, "env");
    EXPECT_EQ(showOf(*e.graph, e.renderNode), "sum");
    EXPECT_EQ(e.graph->sourceOf({e.renderNode, "envmap"})->str(), "env.envmap");
    EXPECT_NE(e.renderNote.find("EnvMap"), std::string::npos) << e.renderNote;
    EXPECT_EQ(e.deltaNode, "");
    EXPECT_FALSE(imageOf(*e.graph, e.renderNode).empty());
}

TEST_F(ViewPlanTest, ASceneHasNoMapAndAnUnknownNodeIsAnError) {
    const ViewPlan s = planView(graph_->snapshot(), "scene", "", ImageLayer::Sum);
    EXPECT_EQ(s.mapNode, "");
    EXPECT_NE(s.mapNote.find("Scene has no map"), std::string::npos) << s.mapNote;
    EXPECT_EQ(s.renderNode, "render");
    EXPECT_THROW(planView(graph_->snapshot(), "nope", "", ImageLayer::Sum), Error);
    EXPECT_THROW(planView(graph_->snapshot(), "sel", "nope", ImageLayer::Sum), Error);
    // Without a Render the viewer still lights the map, with a Render's defaults.
    graph_->removeNode("render");
    const ViewPlan m = planView(graph_->snapshot(), "bright", "", ImageLayer::Sum);
    ASSERT_EQ(m.renderNode, viewerRenderId("bright"));
    EXPECT_EQ(m.graph->sourceOf({m.renderNode, "scene"})->str(), "scene.scene");  // the node it shows reads it
    EXPECT_FALSE(imageOf(*m.graph, m.renderNode).empty());
}

TEST_F(ViewPlanTest, AStrokeNodeIsPaintedOnItsOwnScene) {
    // A second scene node (same file): the viewed render shows "scene", the stroke node reads "scene2".
    graph_->addNode("envy.Scene", "scene2");
    graph_->setParam("scene2", "file", std::string("tiny.scene.json"));
    graph_->setParam("scene2", "cache_dir", std::string("cache"));
    graph_->addNode("envy.Select", "sel2");
    graph_->connect({"env", "envmap"}, {"sel2", "envmap"});
    graph_->connect({"scene2", "scene"}, {"sel2", "scene"});
    const ViewPlan same = planView(graph_->snapshot(), "render", "", ImageLayer::Sum, "sel");
    EXPECT_EQ(same.renderNode, "render");
    const ViewPlan other = planView(graph_->snapshot(), "render", "", ImageLayer::Sum, "sel2");
    EXPECT_EQ(other.renderNode, viewerRenderId("sel2"));
    EXPECT_EQ(other.graph->sourceOf({other.renderNode, "scene"})->str(), "scene2.scene");
    // Viewing the EnvMap (the bug: V on it blanked the viewer and blocked painting) still
    // renders the stroke node's scene.
    const ViewPlan env = planView(graph_->snapshot(), "env", "", ImageLayer::Sum, "sel");
    EXPECT_EQ(env.graph->sourceOf({env.renderNode, "scene"})->str(), "scene.scene");
    EXPECT_EQ(env.mapNode, "env");
}

TEST_F(ViewPlanTest, HoveringAPixelReadsItsTopLightTexelsOnceTheRenderIsCached) {
    RenderPixelQuery q(ev_);
    const ViewPlan p = planView(graph_->snapshot(), "render", "", ImageLayer::Foreground);
    EXPECT_FALSE(q.query(*p.graph, "render", 1, 5, 20, 4));  // nothing evaluated yet: no wait
    imageOf(*p.graph, "render");
    const auto got = q.query(*p.graph, "render", 1, 5, 20, 4);
    ASSERT_TRUE(got);
    // Independently: the exact transport row of pixel (5, 20) times Lf of "bright".
    const Scene scene = loadScene((dir_ / "tiny.scene.json").string());
    const auto transport = TransportCache::openOrBuild(scene, (dir_ / "cache").string());
    auto layers = valueAs<LayersValue>(ev_.evaluate(graph_->data(), "bright", "layers", 1));
    const CubeMap light = lightForTransport(layers->foreground(), transport->lightFaceRes());
    const PixelLighting want = pixelLighting(*transport, light, 20 * 24 + 5, 4);
    EXPECT_EQ(got->value, want.value);
    ASSERT_EQ(got->top.size(), want.top.size());
    for (size_t i = 0; i < want.top.size(); ++i) EXPECT_EQ(got->top[i].texel, want.top[i].texel);
    EXPECT_FALSE(q.query(*p.graph, "render", 1, 24, 0, 4));  // outside
    EXPECT_THROW(q.query(*p.graph, "sel", 1, 0, 0, 4), Error);
}

TEST_F(ViewPlanTest, TranslateShadowExposesOmegaRTAndThePivotDirection) {
    // Move the sphere's shadow (sel's foreground is the sun) to a ground point beside it.
    const Vec3 sun = testing::kTinySun, centre(0, 0.8f, 0);
    const Vec3 shadow = centre - sun * (centre.y / sun.y);
    const json sel = std::get<JsonBlob>(graph_->data().findNode("sel")->param("strokes").constant()).json();
    json strokes = {{"reference", sel["in"]},
                    {"target", {{{"points", {testing::tinyPixelOf(dir_, shadow + Vec3(0.2f, 0, 0.45f))}}, {"radius", 1.5}}}}};
    graph_->addNode("envy.TranslateShadow", "move");
    graph_->setParam("move", "strokes", JsonBlob(strokes));
    graph_->connect({"sel", "layers"}, {"move", "layers"});
    graph_->connect({"scene", "scene"}, {"move", "scene"});
    auto moved = valueAs<LayersValue>(ev_.evaluate(graph_->data(), "move", "layers", 1));
    ASSERT_TRUE(moved && moved->translationMarks());
    const TranslationMarks& m = *moved->translationMarks();
    // What core/edit computes from the same strokes.
    const Scene scene = loadScene((dir_ / "tiny.scene.json").string());
    const auto transport = TransportCache::openOrBuild(scene, (dir_ / "cache").string());
    const RayTracer tracer(scene);
    auto in = valueAs<LayersValue>(ev_.evaluate(graph_->data(), "sel", "layers", 1));
    const StrokeSet set = strokesFromJson(strokes, "strokes");
    const TranslationResult r = translateShadow(in->toLayers(), *transport, tracer, set);
    EXPECT_EQ(m.reference, r.from);
    EXPECT_EQ(m.target, r.to);
    EXPECT_NEAR(glm::distance(m.applied, r.to), 0, 1e-5);
    ASSERT_TRUE(m.hasPivot);
    Vec3 mean(0);
    int n = 0;
    for (uint32_t px : rasterizeGroup(set, "reference", 24, 24))
        if (transport->pixel(px).hit) mean += transport->pixel(px).position, ++n;
    mean /= float(n);
    EXPECT_NEAR(glm::distance(m.pivotDirection, glm::normalize(r.pivot - mean)), 0, 1e-5);
    // §3.2: the pivot lies between the shadow and the light the rays came from (the
    // foreground's brightest texel, the sun as the 4² light sees it).
    const Vec3 light = in->foreground().brightestDirection();
    EXPECT_GT(glm::dot(m.pivotDirection, light), std::cos(glm::radians(10.0f))) << glm::dot(m.pivotDirection, sun);
    // The map view draws them.
    const MapView v = makeMapView({moved, ImageLayer::Sum, nullptr}, {MapProjection::LatLong, 32}, {false, false, false, true});
    EXPECT_EQ(v.markers.size(), 3u);
    EXPECT_FALSE(v.arrows.empty());
}

}  // namespace
}  // namespace envy::nodes
