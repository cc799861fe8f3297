// The split viewer and its map view (app/gui/split_viewer.h, map_view.h, map_view_bar.h)
// over the tiny scene, driven through the real widgets on the offscreen platform. What is
// asserted comes from the model, the evaluator or the pixels, not from a widget's claims.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QThread>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "app/gui/document.h"
#include "app/gui/main_window.h"
#include "app/gui/map_view.h"
#include "app/gui/map_view_bar.h"
#include "app/gui/split_viewer.h"
#include "app/gui/viewer.h"
#include "nodes/graph_file.h"
#include "tests/gui/event_wait.h"
#include "tests/nodes/tiny_scene.h"

namespace envy::gui {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace envy::nodes;

class MapViewGui : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("envy-gui-map-" + std::to_string(::getpid()));
        fs::create_directories(dir_ / "cache");
        testing::writeTinySceneAndSky(dir_);
        json g = {{"format", "envylight-graph"},
                  {"version", 1},
                  {"nodes",
                   {{{"id", "scene"}, {"type", "envy.Scene"}, {"position", {0, 200}},
                     {"params", {{"file", "tiny.scene.json"}, {"cache_dir", "cache"}}}},
                    {{"id", "env"}, {"type", "envy.EnvMap"}, {"position", {0, 0}}, {"params", {{"file", "sky.exr"}, {"face_res", 8}}}},
                    {{"id", "sel"}, {"type", "envy.Select"}, {"position", {200, 0}},
                     {"params", {{"strokes", testing::tinyShadowStrokes(dir_)}, {"kind", "shadow"}}}},
                    {{"id", "render"}, {"type", "envy.Render"}, {"position", {400, 100}}, {"params", {{"terms", 96}}}}}},
                  {"connections",
                   {{{"from", "env.envmap"}, {"to", "sel.envmap"}},
                    {{"from", "scene.scene"}, {"to", "sel.scene"}},
                    {{"from", "scene.scene"}, {"to", "render.scene"}},
                    {{"from", "sel.layers"}, {"to", "render.layers"}}}}};
        std::ofstream(dir_ / "graph.envy") << g.dump(2);
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }

    void SetUp() override {
        w_ = std::make_unique<MainWindow>();
        ASSERT_TRUE(w_->openFile(QString::fromStdString((dir_ / "graph.envy").string()))) << w_->lastError().toStdString();
        w_->resize(1400, 900);
        w_->show();
    }
    void TearDown() override { w_.reset(); }

    Graph& graph() { return w_->document().graph(); }
    MapViewWidget& map() { return w_->splitViewer().mapView(); }
    MapViewBar& bar() { return w_->mapViewBar(); }
    /// Both panes show what the current graph and controls ask for.
    bool waitForBoth() {
        return waitFor([&] {
            return w_->shownRevision() == graph().revision() && !w_->preview().busy() && !w_->viewer().image().isNull() &&
                   w_->viewer().error().isEmpty() && !w_->splitViewer().mapPreview().busy() && !map().image().isNull() &&
                   map().error().isEmpty();
        });
    }
    void move(QWidget* target, QPointF at) {
        QMouseEvent e(QEvent::MouseMove, at, target->mapToGlobal(at.toPoint()), Qt::NoButton, Qt::NoButton, Qt::NoModifier);
        QApplication::sendEvent(target, &e);
    }
    /// Saves the window for a person to look at when ENVY_GUI_SHOTS names a folder.
    void shot(const char* name) {
        if (const char* d = std::getenv("ENVY_GUI_SHOTS")) w_->grab().save(QString("%1/%2.png").arg(d, name));
    }
    size_t overlayPixels(uint8_t r, uint8_t g) {
        size_t n = 0;
        const auto& o = map().view()->overlay;
        for (size_t i = 0; i + 3 < o.size(); i += 4) n += o[i + 3] > 0 && o[i] == r && o[i + 1] == g;
        return n;
    }

    static inline fs::path dir_;
    std::unique_ptr<MainWindow> w_;
};

TEST_F(MapViewGui, TheRenderAndItsMapShowSideBySideInBothProjections) {
    ASSERT_TRUE(waitForBoth()) << w_->viewer().error().toStdString() << map().error().toStdString();
    shot("split-latlong");
    ASSERT_TRUE(map().view());
    EXPECT_EQ(map().view()->layout.projection, MapProjection::LatLong);
    EXPECT_EQ(map().image().size(), QSize(512, 256));
    // The map is the Render's input: sel's Lf + Lb, i.e. the EnvMap itself.
    auto env = valueAs<EnvMapValue>(w_->preview().evaluator().evaluate(graph().data(), "env", "envmap", 1));
    for (size_t k = 0; k < env->map().texelCount(); ++k) ASSERT_EQ((*map().view()->map)[k], env->map()[k]) << k;
    // The selection's outline is drawn (yellow) by default.
    EXPECT_GT(overlayPixels(255, 220), 10u);

    bar().projectionBox().setCurrentIndex(bar().projectionBox().findData(int(MapProjection::Hemispheres)));
    ASSERT_TRUE(waitFor([&] { return map().view() && map().view()->layout.projection == MapProjection::Hemispheres; }));
    shot("split-hemispheres");
    EXPECT_EQ(map().image().pixelColor(0, 0), QColor(0, 0, 0));  // outside the discs
    EXPECT_NE(map().image().pixelColor(128, 128), QColor(0, 0, 0));  // the zenith
    // H toggles back.
    QAction* h = nullptr;
    for (QAction* a : w_->actions())
        if (a->shortcut() == QKeySequence(Qt::Key_H)) h = a;
    ASSERT_TRUE(h);
    h->trigger();
    EXPECT_TRUE(waitFor([&] { return map().view()->layout.projection == MapProjection::LatLong; }));
}

TEST_F(MapViewGui, TheLayerControlSwitchesTheMapAndTheRenderThroughTheRendersShow) {
    ASSERT_TRUE(waitForBoth());
    const QImage sum = w_->viewer().image();
    bar().setLayer(ImageLayer::Foreground);
    ASSERT_TRUE(waitFor([&] { return !w_->preview().busy() && w_->viewer().image() != sum; }));
    ASSERT_TRUE(waitForBoth());
    shot("layer-foreground");
    const ViewPlan& plan = w_->splitViewer().plan();
    EXPECT_EQ(plan.renderNode, "render");
    EXPECT_EQ(std::get<std::string>(plan.graph->findNode("render")->param("show").constant()), "foreground");
    // The model is untouched: the layer is the viewer's, not an edit.
    EXPECT_EQ(std::get<std::string>(graph().data().findNode("render")->param("show").constant()), "sum");
    EXPECT_FALSE(w_->isWindowModified());
    auto sel = valueAs<LayersValue>(w_->preview().evaluator().evaluate(graph().data(), "sel", "layers", 1));
    EXPECT_TRUE(waitFor([&] { return map().view()->map.get() == sel->foregroundPtr().get(); }));
    // The viewer shows exactly the Render with show = foreground.
    graph().setParam("render", "show", std::string("foreground"));
    auto fg = valueAs<ImageValue>(w_->preview().evaluator().evaluate(graph().data(), "render", "image", 1));
    const DisplayTransform& display = *w_->preview().currentDisplay();
    EXPECT_EQ(toDisplayImage(fg->image(), display), w_->viewer().image());
}

TEST_F(MapViewGui, ViewingTheEnvMapKeepsARenderToPaintOn) {
    ASSERT_TRUE(waitForBoth());
    w_->document().select("env");
    w_->viewSelected();  // V on a node without an Image output
    ASSERT_TRUE(waitFor([&] { return w_->splitViewer().plan().mapNode == "env"; }));
    ASSERT_TRUE(waitForBoth()) << w_->viewer().error().toStdString();
    EXPECT_EQ(w_->splitViewer().plan().renderNode, viewerRenderId("env"));
    // Painting on the Select still works: it is drawn on its scene's render.
    w_->document().select("sel");
    ASSERT_TRUE(waitForBoth());
    ASSERT_TRUE(w_->viewer().painting());
    const size_t before = std::get<JsonBlob>(graph().data().findNode("sel")->param("strokes").constant()).json()["in"].size();
    const QPointF a = w_->viewer().toWidget({10, 10}), b = w_->viewer().toWidget({12, 11});
    QMouseEvent press(QEvent::MouseButtonPress, a, w_->viewer().mapToGlobal(a.toPoint()), Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w_->viewer(), &press);
    QMouseEvent drag(QEvent::MouseMove, b, w_->viewer().mapToGlobal(b.toPoint()), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w_->viewer(), &drag);
    QMouseEvent release(QEvent::MouseButtonRelease, b, w_->viewer().mapToGlobal(b.toPoint()), Qt::LeftButton, Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(&w_->viewer(), &release);
    EXPECT_EQ(std::get<JsonBlob>(graph().data().findNode("sel")->param("strokes").constant()).json()["in"].size(), before + 1);
    // A Scene has no map: the map pane says so.
    w_->document().select("scene");
    w_->viewSelected();
    ASSERT_TRUE(waitFor([&] { return map().error().contains("Scene has no map"); })) << map().error().toStdString();
}

TEST_F(MapViewGui, HoveringReadsThePixelAndMarksItsLightOnTheMap) {
    ASSERT_TRUE(waitForBoth());
    Viewer& v = w_->viewer();
    move(&v, v.toWidget({5.5, 20.5}));
    const QString text = w_->splitViewer().readout()->text();
    EXPECT_TRUE(text.startsWith("render (5, 20): ")) << text.toStdString();
    EXPECT_TRUE(text.contains("lit most from az")) << text.toStdString();
    EXPECT_FALSE(map().highlight().empty());
    EXPECT_LE(map().highlight().size(), 8u);
    shot("hover");
    // The map under the cursor: its direction and radiance.
    const auto& layout = map().view()->layout;
    const Vec2 below = *layout.position(Vec3(0, -1, 0.2f));  // away from the sun: the sky of 0.125
    move(&map(), map().toWidget(QPointF(below.x, below.y)));
    const QString m = w_->splitViewer().readout()->text();
    EXPECT_TRUE(m.startsWith("map az 0.0° el -78.7°")) << m.toStdString();
    EXPECT_TRUE(m.contains("radiance 0.125 0.125 0.125")) << m.toStdString();
}

TEST_F(MapViewGui, DeltaAndTheOverlaysToggle) {
    ASSERT_TRUE(waitForBoth());
    EXPECT_EQ(overlayPixels(240, 50) + overlayPixels(40, 230), 0u);  // Δ is off by default
    bar().deltaAction().setChecked(true);
    ASSERT_TRUE(waitFor([&] { return overlayPixels(240, 50) > 0; }))  // −Δ at the sun: a shadow's light
        << overlayPixels(40, 230) << " green; " << map().error().toStdString() << w_->splitViewer().readout()->text().toStdString();
    shot("delta");
    bar().outlineAction().setChecked(false);
    bar().deltaAction().setChecked(false);
    ASSERT_TRUE(waitFor([&] { return overlayPixels(240, 50) == 0 && overlayPixels(255, 220) == 0; }));
    EXPECT_EQ(map().view()->markers.size(), 1u);  // ω_c
    bar().brightestAction().setChecked(false);
    ASSERT_TRUE(waitFor([&] { return map().view()->markers.empty(); }));
    bar().setMapShown(false);
    EXPECT_FALSE(map().isVisible());
}

}  // namespace
}  // namespace envy::gui
