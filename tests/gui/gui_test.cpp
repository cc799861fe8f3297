// The GUI over the tiny scene (tests/nodes/tiny_scene.h): the real main window, driven through
// its widgets and events on the offscreen platform. Each test asserts what the Graph (the
// model) or the viewer's pixels say, not what a widget claims about itself.
#include <gtest/gtest.h>

#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QGraphicsSceneMouseEvent>
#include <QMouseEvent>
#include <QThread>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "app/gui/document.h"
#include "app/gui/graph_view.h"
#include "app/gui/main_window.h"
#include "app/gui/param_panel.h"
#include "app/gui/viewer.h"
#include "nodes/graph_file.h"
#include "tests/gui/event_wait.h"
#include "tests/nodes/tiny_scene.h"

namespace envy::gui {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace envy::nodes;

/// A folder with the tiny scene and sky, and graph.envy: EnvMap and Scene → Select → Render.
class GuiTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("envy-gui-" + std::to_string(::getpid()));
        fs::create_directories(dir_ / "cache");
        testing::writeTinySceneAndSky(dir_);
        json g = {{"format", "envylight-graph"},
                  {"version", 1},
                  {"frames", {{"start", 1}, {"end", 3}}},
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
        ASSERT_TRUE(w_->openFile(path("graph.envy"))) << w_->lastError().toStdString();
        w_->show();
    }
    void TearDown() override { w_.reset(); }

    static QString path(const std::string& name) { return QString::fromStdString((dir_ / name).string()); }
    Graph& graph() { return w_->document().graph(); }
    /// Waits until the viewer shows an image evaluated from the current graph, with no error.
    bool waitForImage() {
        return waitFor([&] {
            return w_->shownRevision() == graph().revision() && !w_->preview().busy() && !w_->viewer().image().isNull() &&
                   w_->viewer().error().isEmpty();
        });
    }
    json strokesOf(const std::string& node) {
        return std::get<JsonBlob>(graph().data().findNode(node)->param("strokes").constant()).json();
    }
    void mouse(QWidget* target, QEvent::Type type, QPointF at, Qt::MouseButton button) {
        const Qt::MouseButtons held = type == QEvent::MouseButtonRelease ? Qt::NoButton : Qt::MouseButtons(button);
        QMouseEvent e(type, at, target->mapToGlobal(at.toPoint()), type == QEvent::MouseMove ? Qt::NoButton : button, held,
                      Qt::NoModifier);
        QApplication::sendEvent(target, &e);
    }

    static inline fs::path dir_;
    std::unique_ptr<MainWindow> w_;
};

TEST_F(GuiTest, TheSceneHasAnItemPerNodeAndACurvePerConnectionAndFollowsTheGraph) {
    GraphScene& s = w_->graphScene();
    EXPECT_EQ(s.nodeCount(), 4u);
    EXPECT_EQ(s.edgeCount(), graph().data().connections().size());
    ASSERT_TRUE(s.nodeItem("render"));
    EXPECT_EQ(s.nodeItem("render")->pos(), QPointF(400, 100));
    EXPECT_EQ(s.edges().count({"render", "layers"}), 1u);

    // Mutations made outside the GUI, straight on the model.
    graph().addNode("envy.Brightness", "bright", glm::dvec2(300, 300));
    graph().connect({"sel", "layers"}, {"bright", "layers"});
    EXPECT_EQ(s.nodeCount(), 5u);
    EXPECT_EQ(s.edgeCount(), 5u);
    ASSERT_TRUE(s.nodeItem("bright"));
    EXPECT_EQ(s.nodeItem("bright")->pos(), QPointF(300, 300));
    graph().setPosition("bright", glm::dvec2(320, 310));
    EXPECT_EQ(s.nodeItem("bright")->pos(), QPointF(320, 310));
    // The curve ends at the input dot of the node where it now is.
    EXPECT_EQ(s.edges().at({"bright", "layers"})->path().currentPosition(), s.nodeItem("bright")->inputPos("layers"));
    graph().removeNode("sel");  // and its four connections
    EXPECT_EQ(s.nodeCount(), 4u);
    EXPECT_EQ(s.edgeCount(), 1u);
    EXPECT_EQ(s.nodeItem("sel"), nullptr);
    EXPECT_TRUE(w_->isWindowModified());
}

TEST_F(GuiTest, DraggingANodeMovesItInTheGraph) {
    GraphScene& s = w_->graphScene();
    NodeItem* item = s.nodeItem("env");
    ASSERT_TRUE(item);
    item->setPos(50, 60);  // as a mouse drag does, then the button goes up
    QGraphicsSceneMouseEvent release(QEvent::GraphicsSceneMouseRelease);
    release.setButton(Qt::LeftButton);
    QApplication::sendEvent(&s, &release);
    EXPECT_EQ(graph().data().findNode("env")->position, glm::dvec2(50, 60));
}

TEST_F(GuiTest, ConnectingPortsGoesThroughTheGraphAndARefusalIsReported) {
    GraphScene& s = w_->graphScene();
    const std::string b = s.addNodeAt("envy.Brightness", QPointF(600, 0));
    ASSERT_FALSE(b.empty());
    EXPECT_TRUE(s.connectPorts({"sel", "layers"}, {b, "layers"}));
    EXPECT_EQ(graph().data().sourceOf({b, "layers"})->str(), "sel.layers");
    EXPECT_EQ(s.edgeCount(), 5u);
    QString said;
    QObject::connect(&s, &GraphScene::message, [&](const QString& m) { said = m; });
    EXPECT_FALSE(s.connectPorts({"env", "envmap"}, {"render", "scene"}));  // an EnvMap into a Scene input
    EXPECT_TRUE(said.contains("render")) << said.toStdString();
    EXPECT_EQ(graph().data().sourceOf({"render", "scene"})->str(), "scene.scene");
}

TEST_F(GuiTest, DeleteRemovesTheSelectedNodeAndTheViewerSaysWhatToDo) {
    w_->document().select("render");
    w_->graphScene().removeSelected();
    EXPECT_EQ(graph().data().findNode("render"), nullptr);
    EXPECT_EQ(w_->graphScene().nodeCount(), 3u);
    EXPECT_EQ(w_->document().selected(), "");
    EXPECT_EQ(w_->paramPanel().node(), "");
    // No Render node is left to view.
    ASSERT_TRUE(waitFor([&] { return w_->viewer().error().contains("Nothing to view"); }));
    EXPECT_TRUE(w_->viewer().image().isNull());
}

TEST_F(GuiTest, EditingAFloatThroughItsWidgetChangesTheGraphAndARefusalReverts) {
    w_->document().select("sel");
    ParamPanel& p = w_->paramPanel();
    auto* box = qobject_cast<QDoubleSpinBox*>(p.editor("eps_scale"));
    ASSERT_TRUE(box);
    EXPECT_EQ(box->maximum(), 1000.0);  // the spec's range
    box->setValue(2.5);
    EXPECT_EQ(std::get<double>(graph().data().findNode("sel")->param("eps_scale").constant()), 2.5);

    QString said;
    QObject::connect(&p, &ParamPanel::message, [&](const QString& m) { said = m; });
    EXPECT_FALSE(p.apply("eps_scale", 5000.0));  // out of [0, 1000]
    EXPECT_TRUE(said.contains("sel")) << said.toStdString();
    EXPECT_EQ(std::get<double>(graph().data().findNode("sel")->param("eps_scale").constant()), 2.5);
    EXPECT_EQ(box->value(), 2.5);
}

/// The three spin boxes of a triple editor (colour, rotation, direction), in order.
std::vector<QDoubleSpinBox*> tripleBoxes(QWidget* editor) {
    std::vector<QDoubleSpinBox*> boxes;
    if (editor)
        for (auto* b : editor->findChildren<QDoubleSpinBox*>(QString(), Qt::FindDirectChildrenOnly)) boxes.push_back(b);
    return boxes;
}

TEST_F(GuiTest, RotationAndDirectionEditorsSetTheGraphsValues) {
    w_->document().select("env");
    auto rot = tripleBoxes(w_->paramPanel().editor("rotation"));
    ASSERT_EQ(rot.size(), 3u);
    rot[1]->setValue(90.0);
    EXPECT_EQ(std::get<Rotation>(graph().data().findNode("env")->param("rotation").constant()), Rotation::euler({0, 90, 0}));
    // A rotation the file gave as a quaternion shows as its Euler angles.
    graph().setParam("env", "rotation", Rotation::quaternion(glm::angleAxis(glm::radians(-30.0), glm::dvec3(1, 0, 0))));
    rot = tripleBoxes(w_->paramPanel().editor("rotation"));
    ASSERT_EQ(rot.size(), 3u);
    EXPECT_NEAR(rot[0]->value(), -30.0, 1e-3);
    EXPECT_NEAR(rot[1]->value(), 0.0, 1e-3);

    graph().addNode("envy.Sharpen", "sharp");
    w_->document().select("sharp");
    auto dir = tripleBoxes(w_->paramPanel().editor("direction"));
    ASSERT_EQ(dir.size(), 3u);
    EXPECT_EQ(dir[1]->value(), 1.0);  // the default (0, 1, 0)
    auto direction = [&] { return glm::normalize(std::get<glm::dvec3>(graph().data().findNode("sharp")->param("direction").constant())); };
    dir[0]->setValue(0.5);
    EXPECT_NEAR(glm::distance(direction(), glm::normalize(glm::dvec3(0.5, 1, 0))), 0, 1e-9);
    // A zero direction is refused and the boxes show the graph's value again.
    QString said;
    QObject::connect(&w_->paramPanel(), &ParamPanel::message, [&](const QString& m) { said = m; });
    dir[0]->setValue(0.0);  // (0, 1, 0): accepted
    dir[1]->setValue(0.0);  // (0, 0, 0): refused
    EXPECT_TRUE(said.contains("sharp")) << said.toStdString();
    EXPECT_NEAR(glm::distance(direction(), glm::dvec3(0, 1, 0)), 0, 1e-9);
    dir = tripleBoxes(w_->paramPanel().editor("direction"));
    ASSERT_EQ(dir.size(), 3u);
    EXPECT_GT(dir[1]->value(), 0.5);  // the graph's value again, not the refused 0
}

TEST_F(GuiTest, UndoAndRedoTakeBackOneUserActionEach) {
    auto eps = [&] { return std::get<double>(graph().data().findNode("sel")->param("eps_scale").constant()); };
    const double before = eps();
    w_->document().select("sel");
    auto* box = qobject_cast<QDoubleSpinBox*>(w_->paramPanel().editor("eps_scale"));
    ASSERT_TRUE(box);
    box->setValue(before + 1.5);
    QApplication::processEvents();  // the turn of the event loop closes the step
    graph().removeNode("render");   // connections first, then the node: one action
    QApplication::processEvents();
    ASSERT_FALSE(graph().data().findNode("render"));

    w_->undo();
    ASSERT_TRUE(graph().data().findNode("render"));
    EXPECT_EQ(graph().data().sourceOf({"render", "scene"})->str(), "scene.scene");
    EXPECT_EQ(eps(), before + 1.5);
    EXPECT_EQ(w_->document().selected(), "sel");  // the selection stays
    w_->undo();
    EXPECT_EQ(eps(), before);
    box = qobject_cast<QDoubleSpinBox*>(w_->paramPanel().editor("eps_scale"));
    ASSERT_TRUE(box);
    EXPECT_EQ(box->value(), before);  // the panel shows the restored value
    w_->redo();
    EXPECT_EQ(eps(), before + 1.5);
    EXPECT_TRUE(waitForImage()) << w_->viewer().error().toStdString();  // and the viewer follows
}

TEST_F(GuiTest, AKeyframedParameterGetsAKeyOnTheCurrentFrame) {
    graph().setParam("env", "exposure", Param::animated({{1, 0.0, Interp::Linear}, {3, 1.0, Interp::Linear}}));
    w_->document().setFrame(2);
    w_->document().select("env");
    auto* box = qobject_cast<QDoubleSpinBox*>(w_->paramPanel().editor("exposure"));
    ASSERT_TRUE(box);
    EXPECT_DOUBLE_EQ(box->value(), 0.5);  // the value at frame 2
    box->setValue(2.0);
    const Param& p = graph().data().findNode("env")->param("exposure");
    ASSERT_EQ(p.keys().size(), 3u);
    EXPECT_EQ(p.keys()[1].frame, 2);
    EXPECT_EQ(std::get<double>(p.keys()[1].value), 2.0);
}

TEST_F(GuiTest, TheViewerShowsTheRenderAsAnIndependentEvaluationGivesIt) {
    ASSERT_TRUE(waitForImage()) << w_->viewer().error().toStdString();
    const QImage shown = w_->viewer().image();
    Evaluator ev;
    auto img = valueAs<ImageValue>(ev.evaluate(graph().data(), "render", "image", 1));
    ASSERT_TRUE(img);
    const QImage expected = toDisplayImage(img->image(), DisplayTransform(DisplaySettings{}));
    ASSERT_EQ(shown.size(), QSize(24, 24));
    EXPECT_EQ(shown, expected);
    // Not a flat picture: the lit sphere and ground differ from each other.
    EXPECT_NE(shown.pixel(12, 8), shown.pixel(1, 23));
    EXPECT_GE(w_->lastEvalMs(), 0.0);
}

TEST_F(GuiTest, TheViewersExposureAndViewReShowTheImageThroughThem) {
    ASSERT_TRUE(waitForImage()) << w_->viewer().error().toStdString();
    const QImage before = w_->viewer().image();
    Evaluator ev;
    auto img = valueAs<ImageValue>(ev.evaluate(graph().data(), "render", "image", 1));
    ASSERT_TRUE(img);
    // One stop up: the image shown is the render through the display transform at +1.
    const uint64_t evaluations = w_->preview().evaluator().stats().evaluations;
    w_->viewerExposure().setValue(1.0);
    DisplaySettings plus1;
    plus1.exposure = 1.0f;
    const QImage expected = toDisplayImage(img->image(), DisplayTransform(plus1));
    ASSERT_NE(expected, before);
    ASSERT_TRUE(waitFor([&] { return w_->viewer().image() == expected; })) << "the viewer did not show the +1 stop image";
    EXPECT_EQ(w_->preview().evaluator().stats().evaluations, evaluations) << "no node re-ran: only the display changed";
    EXPECT_GT(qGray(w_->viewer().image().pixel(12, 8)), qGray(before.pixel(12, 8)));
    // Another view of the display, if the config has one, shows the image through it.
    QComboBox& view = w_->viewerView();
    ASSERT_GT(view.count(), 0);
    if (view.count() > 1) {
        const int other = view.currentIndex() == 0 ? 1 : 0;
        view.setCurrentIndex(other);
        emit view.activated(other);
        DisplaySettings s = plus1;
        s.display = w_->viewerDisplay().currentText().toStdString();
        s.view = view.itemText(other).toStdString();
        const QImage throughView = toDisplayImage(img->image(), DisplayTransform(s));
        ASSERT_TRUE(waitFor([&] { return w_->viewer().image() == throughView; })) << s.view;
    }
}

TEST_F(GuiTest, APaintedStrokeSetsTheSelectsStrokesInImagePixels) {
    ASSERT_TRUE(waitForImage()) << w_->viewer().error().toStdString();
    w_->document().select("sel");
    ASSERT_TRUE(waitForImage());
    Viewer& v = w_->viewer();
    ASSERT_TRUE(v.painting());
    w_->brushRadius().setValue(2.0);
    const size_t inBefore = strokesOf("sel")["in"].size(), outBefore = strokesOf("sel")["out"].size();

    mouse(&v, QEvent::MouseButtonPress, v.toWidget({5.5, 6.5}), Qt::LeftButton);
    mouse(&v, QEvent::MouseMove, v.toWidget({8.25, 6.5}), Qt::LeftButton);
    mouse(&v, QEvent::MouseButtonRelease, v.toWidget({10.5, 7.0}), Qt::LeftButton);
    json s = strokesOf("sel");
    ASSERT_EQ(s["in"].size(), inBefore + 1);
    EXPECT_EQ(s["out"].size(), outBefore);
    const json& added = s["in"].back();
    EXPECT_EQ(added["radius"].get<double>(), 2.0);
    ASSERT_EQ(added["points"].size(), 3u);
    const double expect[3][2] = {{5.5, 6.5}, {8.25, 6.5}, {10.5, 7.0}};
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(added["points"][i][0].get<double>(), expect[i][0], 0.02);
        EXPECT_NEAR(added["points"][i][1].get<double>(), expect[i][1], 0.02);
    }

    // The right button paints an out stroke; a single click is a dab.
    mouse(&v, QEvent::MouseButtonPress, v.toWidget({20.5, 20.5}), Qt::RightButton);
    mouse(&v, QEvent::MouseButtonRelease, v.toWidget({20.5, 20.5}), Qt::RightButton);
    s = strokesOf("sel");
    ASSERT_EQ(s["out"].size(), outBefore + 1);
    EXPECT_EQ(s["out"].back()["points"], json::parse("[[20.5, 20.5]]"));
    // The selection with the new strokes still evaluates.
    EXPECT_TRUE(waitForImage()) << w_->viewer().error().toStdString();

    w_->clearStrokes();
    EXPECT_EQ(strokesOf("sel"), json::object());
}

TEST_F(GuiTest, SaveWritesAFileThatLoadsBackEqual) {
    graph().setParam("sel", "eps_scale", 3.0);
    graph().setPosition("render", glm::dvec2(410, 120));
    EXPECT_TRUE(w_->isWindowModified());
    const QString out = path("saved.envy");
    ASSERT_TRUE(w_->saveFile(out)) << w_->lastError().toStdString();
    EXPECT_FALSE(w_->isWindowModified());
    EXPECT_TRUE(w_->windowTitle().startsWith("saved.envy"));
    const GraphData back = loadGraph(out.toStdString());
    GraphData expected = graph().data();
    expected.viewer = w_->document().viewerState();  // the viewer's settings are saved with it
    EXPECT_EQ(graphToText(back, dir_.string()), graphToText(expected, dir_.string()));
    EXPECT_EQ(std::get<double>(back.findNode("sel")->param("eps_scale").constant()), 3.0);
    EXPECT_EQ(back.findNode("render")->position, glm::dvec2(410, 120));
}

TEST_F(GuiTest, OpeningAnInvalidGraphKeepsTheCurrentOneAndSaysWhereItIsWrong) {
    std::ofstream(dir_ / "bad.envy") << R"({"format": "envylight-graph", "version": 1,
  "nodes": [{"id": "env2", "type": "envy.EnvMap", "params": {"exposre": 1}}]})";
    const uint64_t revision = graph().revision();
    EXPECT_FALSE(w_->openFile(path("bad.envy")));
    const std::string err = w_->lastError().toStdString();
    EXPECT_NE(err.find("bad.envy:2:"), std::string::npos) << err;  // file:line:col
    EXPECT_NE(err.find("node 'env2'"), std::string::npos) << err;
    EXPECT_NE(err.find("exposre"), std::string::npos) << err;
    EXPECT_EQ(graph().revision(), revision);
    EXPECT_EQ(w_->graphScene().nodeCount(), 4u);
    EXPECT_TRUE(w_->windowTitle().startsWith("graph.envy"));
}

TEST_F(GuiTest, AFailingNodeShowsItsErrorAndTheGuiStaysUsable) {
    ASSERT_TRUE(waitForImage()) << w_->viewer().error().toStdString();
    graph().setParam("env", "file", std::string("missing.exr"));
    ASSERT_TRUE(waitFor([&] { return w_->shownRevision() == graph().revision() && !w_->viewer().error().isEmpty(); }));
    EXPECT_TRUE(w_->viewer().error().contains("node 'env'")) << w_->viewer().error().toStdString();
    EXPECT_TRUE(w_->graphScene().nodeItem("env")->failed());
    EXPECT_FALSE(w_->graphScene().nodeItem("render")->failed());
    // Still editable; fixing the node brings the image back and clears the mark.
    w_->document().select("env");
    ASSERT_TRUE(w_->paramPanel().apply("file", std::string("sky.exr")));
    EXPECT_TRUE(waitForImage()) << w_->viewer().error().toStdString();
    EXPECT_FALSE(w_->graphScene().nodeItem("env")->failed());
}

TEST_F(GuiTest, TheViewerShowsTheSelectedImageElseTheViewedNode) {
    Document& d = w_->document();
    EXPECT_EQ(d.viewed(), "render");
    graph().addNode("envy.Render", "r2");
    graph().connect({"scene", "scene"}, {"r2", "scene"});
    graph().connect({"env", "envmap"}, {"r2", "envmap"});
    d.select("sel");
    EXPECT_EQ(d.shownOutput(), std::make_pair(std::string("render"), std::string("image")));
    d.select("r2");
    EXPECT_EQ(d.shownOutput().first, "r2");
    w_->viewSelected();
    d.select("sel");
    // A stroke node shows the render it feeds (its strokes are painted there), not r2.
    EXPECT_EQ(d.shownOutput().first, "render");
    d.select("");
    EXPECT_EQ(d.shownOutput().first, "r2");
    EXPECT_TRUE(waitForImage()) << w_->viewer().error().toStdString();
}

}  // namespace
}  // namespace envy::gui
