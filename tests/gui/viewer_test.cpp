// The viewer as a compositor uses it (docs/gui.md, "Viewer"): zoom and pan, strokes under zoom,
// erasing a stroke, slots, the A/B wipe, and the viewer block of the graph file — through the
// real main window on the offscreen platform over the tiny scene. Pixel checks compare the
// widget's drawn pixels with the images it was given, at positions computed from the transform.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QStatusBar>
#include <QThread>
#include <QWheelEvent>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "app/gui/compare_preview.h"
#include "app/gui/document.h"
#include "app/gui/graph_view.h"
#include "app/gui/main_window.h"
#include "app/gui/viewer.h"
#include "app/gui/viewer_bar.h"
#include "nodes/graph_file.h"
#include "nodes/stroke_edit.h"
#include "tests/gui/event_wait.h"
#include "tests/nodes/tiny_scene.h"

// QtGui's own entry for key shortcuts, the one QTest::keyClick uses: true if a shortcut took
// the key (then the widget does not see it).
Q_GUI_EXPORT bool qt_sendShortcutOverrideEvent(QObject* o, ulong timestamp, int k, Qt::KeyboardModifiers mods,
                                               const QString& text, bool autorep, ushort count);

namespace envy::gui {
namespace {

/// Types key \p k (with \p text) into \p w as the keyboard does: shortcuts first.
void typeKey(QWidget* w, int k, const QString& text, Qt::KeyboardModifiers mods = Qt::NoModifier) {
    if (qt_sendShortcutOverrideEvent(w, 0, k, mods, text, false, 1)) return;
    QKeyEvent press(QEvent::KeyPress, k, mods, text), release(QEvent::KeyRelease, k, mods, text);
    QApplication::sendEvent(w, &press);
    QApplication::sendEvent(w, &release);
}

namespace fs = std::filesystem;
using nlohmann::json;
using namespace envy::nodes;

/// The tiny scene: EnvMap and Scene → Select → Render ("render", the sum) and "fg" (the
/// foreground only, so A and B of a wipe differ).
class ViewerTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("envy-viewer-" + std::to_string(::getpid()));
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
                    {{"id", "render"}, {"type", "envy.Render"}, {"position", {400, 100}}, {"params", {{"terms", 96}}}},
                    {{"id", "fg"}, {"type", "envy.Render"}, {"position", {400, 250}},
                     {"params", {{"terms", 96}, {"show", "foreground"}}}}}},
                  {"connections",
                   {{{"from", "env.envmap"}, {"to", "sel.envmap"}},
                    {{"from", "scene.scene"}, {"to", "sel.scene"}},
                    {{"from", "scene.scene"}, {"to", "render.scene"}},
                    {{"from", "sel.layers"}, {"to", "render.layers"}},
                    {{"from", "scene.scene"}, {"to", "fg.scene"}},
                    {{"from", "sel.layers"}, {"to", "fg.layers"}}}}};
        std::ofstream(dir_ / "graph.envy") << g.dump(2);
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }

    void SetUp() override {
        w_ = std::make_unique<MainWindow>();
        ASSERT_TRUE(w_->openFile(path("graph.envy"))) << w_->lastError().toStdString();
        w_->resize(1000, 800);
        w_->show();
        ASSERT_TRUE(waitForImage()) << w_->viewer().error().toStdString();
    }
    void TearDown() override { w_.reset(); }

    static QString path(const std::string& name) { return QString::fromStdString((dir_ / name).string()); }
    Graph& graph() { return w_->document().graph(); }
    Viewer& viewer() { return w_->viewer(); }
    bool waitForImage() {
        return waitFor([&] {
            return w_->shownRevision() == graph().revision() && !w_->preview().busy() && !w_->viewer().image().isNull() &&
                   w_->viewer().error().isEmpty();
        });
    }
    json strokesOf(const std::string& node) {
        return std::get<JsonBlob>(graph().data().findNode(node)->param("strokes").constant()).json();
    }
    void mouse(QEvent::Type type, QPointF at, Qt::MouseButton button, Qt::KeyboardModifiers mods = Qt::NoModifier) {
        const Qt::MouseButtons held = type == QEvent::MouseButtonRelease ? Qt::NoButton : Qt::MouseButtons(button);
        QMouseEvent e(type, at, viewer().mapToGlobal(at.toPoint()), type == QEvent::MouseMove ? Qt::NoButton : button, held,
                      mods);
        QApplication::sendEvent(&viewer(), &e);
    }
    void click(QPointF at, Qt::MouseButton b, Qt::KeyboardModifiers mods = Qt::NoModifier) {
        mouse(QEvent::MouseButtonPress, at, b, mods);
        mouse(QEvent::MouseButtonRelease, at, b, mods);
    }
    void wheel(QPointF at, int delta) {
        QWheelEvent e(at, viewer().mapToGlobal(at.toPoint()), QPoint(), QPoint(0, delta), Qt::NoButton, Qt::NoModifier,
                      Qt::NoScrollPhase, false);
        QApplication::sendEvent(&viewer(), &e);
    }
    QWidget& graphView() { return *w_->graphScene().views().first(); }

    static inline fs::path dir_;
    std::unique_ptr<MainWindow> w_;
};

TEST_F(ViewerTest, TheWheelZoomsAboutTheCursorAndAMiddleDragPans) {
    Viewer& v = viewer();
    ASSERT_TRUE(v.fitted());
    const double fitScale = v.transform().scale();
    EXPECT_NEAR(fitScale, std::min(v.width(), v.height()) / 24.0, 1e-9);  // the 24² image fills the short side
    const QPointF cursor(v.width() * 0.3, v.height() * 0.6);
    const QPointF under = v.toImage(cursor);
    wheel(cursor, 2 * 120);
    EXPECT_NEAR(v.transform().scale(), fitScale * std::sqrt(2.0), 1e-9);  // 2^(1/4) per notch
    EXPECT_NEAR(v.toImage(cursor).x(), under.x(), 1e-9);
    EXPECT_NEAR(v.toImage(cursor).y(), under.y(), 1e-9);
    EXPECT_FALSE(v.fitted());

    const glm::dvec2 before = v.transform().offset();
    mouse(QEvent::MouseButtonPress, {100, 100}, Qt::MiddleButton);
    mouse(QEvent::MouseMove, {130, 90}, Qt::MiddleButton);
    mouse(QEvent::MouseButtonRelease, {130, 90}, Qt::MiddleButton);
    EXPECT_EQ(v.transform().offset(), before + glm::dvec2(30, -10));

    v.oneToOne();
    EXPECT_EQ(v.transform().scale(), 1.0);
    v.fit();
    EXPECT_NEAR(v.transform().scale(), fitScale, 1e-12);
}

TEST_F(ViewerTest, AStrokePaintedAtZoomTwoLandsOnTheImagePixelUnderTheCursorAndIsDrawnThere) {
    w_->document().select("sel");
    ASSERT_TRUE(waitForImage());
    Viewer& v = viewer();
    ASSERT_TRUE(v.painting());
    w_->brushRadius().setValue(1.5);
    // widget = (40, 30) + 2·image, written out rather than asked of the viewer.
    v.setTransform(ViewTransform(2.0, {40, 30}));
    const size_t before = strokesOf("sel")["in"].size();
    click({40 + 2 * 12.5, 30 + 2 * 9.25}, Qt::LeftButton);
    json s = strokesOf("sel");
    ASSERT_EQ(s["in"].size(), before + 1);
    EXPECT_EQ(s["in"].back()["points"], json::parse("[[12.5, 9.25]]"));
    EXPECT_EQ(s["in"].back()["radius"].get<double>(), 1.5);

    // Drawn there: the widget's pixel at the stroke changes when the strokes are shown, a
    // pixel far from every stroke does not.
    ASSERT_TRUE(waitForImage());
    const QImage with = v.grab().toImage();
    v.clearStrokeGroups();
    const QImage without = v.grab().toImage();
    const QPoint at(40 + 25, 30 + 18);
    EXPECT_NE(with.pixel(at), without.pixel(at));
    EXPECT_EQ(with.pixel(3, 3), without.pixel(3, 3));  // outside the image, no stroke

    // The stroke was one undo step.
    QApplication::processEvents();
    w_->undo();
    EXPECT_EQ(strokesOf("sel")["in"].size(), before);
}

TEST_F(ViewerTest, CtrlClickErasesTheStrokeUnderTheCursorAsOneUndoStep) {
    w_->document().select("sel");
    ASSERT_TRUE(waitForImage());
    Viewer& v = viewer();
    w_->brushRadius().setValue(1.0);
    // The places used below are clear of the fixture's strokes.
    for (Vec2 p : {Vec2(3.5f, 3.5f), Vec2(20.5f, 3.5f), Vec2(12.0f, 1.0f)})
        ASSERT_FALSE(strokeUnder(strokesOf("sel"), {"in", "out"}, p, 2.0f)) << p.x << "," << p.y;
    click(v.toWidget({3.5, 3.5}), Qt::LeftButton);
    click(v.toWidget({20.5, 3.5}), Qt::LeftButton);
    QApplication::processEvents();
    const json s = strokesOf("sel");
    const size_t n = s["in"].size();
    ASSERT_GE(n, 2u);
    const json keep = s["in"][n - 1];
    // A click beside every stroke erases nothing.
    click(v.toWidget({12.0, 1.0}), Qt::LeftButton, Qt::ControlModifier);
    QApplication::processEvents();
    EXPECT_EQ(strokesOf("sel"), s);
    // On the first of the two: only it goes.
    click(v.toWidget({3.9, 3.2}), Qt::LeftButton, Qt::ControlModifier);
    QApplication::processEvents();
    json after = strokesOf("sel");
    ASSERT_EQ(after["in"].size(), n - 1);
    EXPECT_EQ(after["in"].back(), keep);
    EXPECT_EQ(after["out"], s["out"]);
    w_->undo();
    EXPECT_EQ(strokesOf("sel"), s);
}

TEST_F(ViewerTest, StrokeNodesPaintOnTheRenderTheyFeedWhateverIsViewed) {
    Document& d = w_->document();
    d.select("env");
    w_->viewSelected();  // the EnvMap: no image of its own
    d.select("sel");
    EXPECT_EQ(d.shownOutput(), std::make_pair(std::string("render"), std::string("image")));
    QApplication::processEvents();
    EXPECT_TRUE(viewer().painting());
    // TranslateShadow takes reference and target strokes the same way.
    graph().addNode("envy.TranslateShadow", "move");
    graph().connect({"sel", "layers"}, {"move", "layers"});
    graph().connect({"scene", "scene"}, {"move", "scene"});
    graph().disconnect({"fg", "layers"});
    graph().connect({"move", "layers"}, {"fg", "layers"});
    d.select("move");
    QApplication::processEvents();
    EXPECT_EQ(d.shownOutput().first, "fg");
    ASSERT_TRUE(viewer().painting());
    click(viewer().toWidget({6.5, 6.5}), Qt::RightButton);
    EXPECT_EQ(strokesOf("move")["target"].size(), 1u);
    // With no Render downstream: no painting, and the viewer says why.
    graph().disconnect({"fg", "layers"});
    EXPECT_FALSE(viewer().painting());
    EXPECT_TRUE(waitFor([&] { return viewer().error().contains("no Render node downstream"); }))
        << viewer().error().toStdString();
    // and a result of the former canvas still on its way does not replace the message.
    waitFor([&] { return false; }, 300);
    EXPECT_TRUE(viewer().error().contains("no Render node downstream")) << viewer().error().toStdString();
}

TEST_F(ViewerTest, BracketsScaleTheBrushAndTheViewerDrawsItsCircle) {
    w_->brushRadius().setValue(4.0);
    w_->viewerBar().scaleBrush(1.25);
    EXPECT_DOUBLE_EQ(w_->brushRadius().value(), 5.0);
    EXPECT_DOUBLE_EQ(viewer().brushRadius(), 5.0);
    w_->viewerBar().scaleBrush(1 / 1.25);
    EXPECT_DOUBLE_EQ(viewer().brushRadius(), 4.0);
}

TEST_F(ViewerTest, DigitsAssignSlotsInTheGraphAndRecallThemElsewhere) {
    QApplication::setActiveWindow(w_.get());
    Document& d = w_->document();
    d.select("fg");
    graphView().setFocus();
    ASSERT_TRUE(waitFor([&] { return QApplication::focusWidget() == &graphView(); }, 2000));
    w_->viewerBar().pressSlot(2);
    EXPECT_EQ(w_->viewerBar().inputSlots().at(2), "fg");
    d.select("render");
    w_->viewerBar().pressSlot(1);
    EXPECT_EQ(w_->viewerBar().inputSlots().at(1), "render");
    // From the viewer: recall.
    viewer().setFocus();
    ASSERT_TRUE(waitFor([&] { return QApplication::focusWidget() == &viewer(); }, 2000));
    w_->viewerBar().pressSlot(2);
    EXPECT_EQ(d.shownOutput().first, "fg");
    EXPECT_EQ(w_->viewerBar().inputSlots().at(1), "render");  // not overwritten
    ASSERT_TRUE(waitForImage());
    w_->viewerBar().pressSlot(1);
    EXPECT_EQ(d.shownOutput().first, "render");
    w_->viewerBar().pressSlot(5);  // empty: nothing changes, a message says so
    EXPECT_EQ(d.shownOutput().first, "render");
    EXPECT_TRUE(w_->statusBar()->currentMessage().contains("Slot 5 is empty"));
    // A removed node leaves its slots.
    graph().removeNode("fg");
    EXPECT_EQ(w_->viewerBar().inputSlots().at(2), "");
}

TEST_F(ViewerTest, TheViewerKeysActAsShortcutsButTextFieldsKeepTheirCharacters) {
    QApplication::setActiveWindow(w_.get());
    Viewer& v = viewer();
    v.setFocus();
    ASSERT_TRUE(waitFor([&] { return QApplication::focusWidget() == &v; }, 2000));
    v.zoomAbout({50, 50}, 3.0);
    typeKey(&v, Qt::Key_F, "f");
    EXPECT_TRUE(v.fitted());
    typeKey(&v, Qt::Key_1, "1", Qt::KeypadModifier);
    EXPECT_EQ(v.transform().scale(), 1.0);
    typeKey(&v, Qt::Key_R, "r");
    EXPECT_EQ(w_->preview().displaySettings().channels, DisplayChannels::Red);
    typeKey(&v, Qt::Key_R, "r");
    EXPECT_EQ(w_->preview().displaySettings().channels, DisplayChannels::RGB);
    const double r = w_->brushRadius().value();
    typeKey(&v, Qt::Key_BracketRight, "]");
    EXPECT_DOUBLE_EQ(w_->brushRadius().value(), std::round(r * 1.25 * 100) / 100);
    // A digit in the node graph assigns the selected node to the slot.
    w_->document().select("fg");
    graphView().setFocus();
    ASSERT_TRUE(waitFor([&] { return QApplication::focusWidget() == &graphView(); }, 2000));
    typeKey(&graphView(), Qt::Key_4, "4");
    EXPECT_EQ(w_->viewerBar().inputSlots().at(4), "fg");
    // Typed into the exposure box, "4" and "r" are text, not slot 4 or the red channel.
    QDoubleSpinBox& exposure = w_->viewerBar().exposure();
    exposure.setFocus();
    ASSERT_TRUE(waitFor([&] { return exposure.hasFocus(); }, 2000));
    exposure.selectAll();
    w_->document().select("render");
    typeKey(&exposure, Qt::Key_4, "4");
    EXPECT_EQ(w_->document().selected(), "render");  // slot 4 (fg) was not recalled
    EXPECT_TRUE(exposure.text().startsWith("4")) << exposure.text().toStdString();
}

TEST_F(ViewerTest, TheWipeDrawsALeftOfTheLineAndBRightOfItAndTheLineDrags) {
    w_->document().select("render");
    ASSERT_TRUE(waitForImage());
    ViewerBar& bar = w_->viewerBar();
    bar.wipeInput().setCurrentText("fg");
    bar.wipeAction().setChecked(true);
    Viewer& v = viewer();
    ASSERT_TRUE(waitFor([&] { return !v.compareImage().isNull() && !bar.compare().busy(); }));
    ASSERT_NE(v.image(), v.compareImage());  // the sum and the foreground differ
    const QImage a = v.image(), b = v.compareImage();
    const QImage shown = v.grab().toImage();
    const double line = v.toWidget({v.wipe().lineX(24), 0}).x();
    int checkedA = 0, checkedB = 0;
    for (int y = 2; y < 22; y += 3)
        for (int x = 0; x < 24; ++x) {
            const QPointF c = v.toWidget({x + 0.5, y + 0.5});
            if (std::abs(c.x() - line) < v.transform().scale()) continue;  // the line itself
            const QRgb want = c.x() < line ? a.pixel(x, y) : b.pixel(x, y);
            EXPECT_EQ(shown.pixel(c.toPoint()), want) << x << "," << y;
            (c.x() < line ? checkedA : checkedB) += 1;
        }
    EXPECT_GT(checkedA, 50);
    EXPECT_GT(checkedB, 50);
    // Dragging the line moves it to the image x under the cursor.
    const double y = v.toWidget({0, 12}).y();
    mouse(QEvent::MouseButtonPress, {line, y}, Qt::LeftButton);
    mouse(QEvent::MouseMove, v.toWidget({6, 12}), Qt::LeftButton);
    mouse(QEvent::MouseButtonRelease, v.toWidget({6, 12}), Qt::LeftButton);
    EXPECT_NEAR(v.wipe().position, 0.25, 1e-9);
    bar.wipeAction().setChecked(false);
    EXPECT_TRUE(v.compareImage().isNull());
}

TEST_F(ViewerTest, TheViewerSettingsAreSavedWithTheGraphAndRestoredOnOpen) {
    ViewerBar& bar = w_->viewerBar();
    bar.toggleChannels(DisplayChannels::Luminance);
    bar.gamma().setValue(2.0);
    bar.exposure().setValue(-1.0);
    const int look = bar.look().findText("Darker (-1 stop)");
    ASSERT_GE(look, 0);
    bar.look().setCurrentIndex(look);
    emit bar.look().activated(look);
    EXPECT_EQ(w_->preview().displaySettings().look, "Darker (-1 stop)");
    EXPECT_EQ(w_->preview().displaySettings().channels, DisplayChannels::Luminance);
    ASSERT_TRUE(w_->saveFile(path("viewer.envy")));
    const GraphData saved = loadGraph(path("viewer.envy").toStdString());
    ASSERT_TRUE(saved.viewer);
    EXPECT_EQ(saved.viewer->look, "Darker (-1 stop)");
    EXPECT_EQ(saved.viewer->gamma, 2.0);

    MainWindow other;
    ASSERT_TRUE(other.openFile(path("viewer.envy")));
    ViewerBar& ob = other.viewerBar();
    EXPECT_EQ(ob.state(), bar.state());
    EXPECT_EQ(ob.channels().currentText(), "Luminance");
    EXPECT_EQ(other.preview().displaySettings().gamma, 2.0f);
    EXPECT_EQ(other.preview().displaySettings().exposure, -1.0f);

    // A look this config lacks: the rest is kept, the look dropped, and a message says so.
    json j = json::parse(std::ifstream(path("viewer.envy").toStdString()));
    j["viewer"]["look"] = "Punchy";
    std::ofstream(dir_ / "punchy.envy") << j.dump(2);
    ASSERT_TRUE(other.openFile(path("punchy.envy")));
    EXPECT_EQ(ob.look().currentText(), "None");
    EXPECT_EQ(other.preview().displaySettings().look, "");
    EXPECT_EQ(other.preview().displaySettings().gamma, 2.0f);
    EXPECT_TRUE(waitFor([&] { return other.statusBar()->currentMessage().contains("unknown look \"Punchy\""); }, 2000))
        << other.statusBar()->currentMessage().toStdString();
}

}  // namespace
}  // namespace envy::gui
