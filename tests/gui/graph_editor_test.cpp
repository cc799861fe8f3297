// The node editor as a user drives it (issue 13, "Node editor"): the real main window on the
// offscreen platform, keys and mouse through QTest and real events. Each test checks the
// Graph (the model), the clipboard's text or where nodes land in the viewport.
#include <gtest/gtest.h>

#include <QApplication>
#include <QClipboard>
#include <QElapsedTimer>
#include <QLineEdit>
#include <QListWidget>
#include <QTest>
#include <QThread>
#include <QWheelEvent>

#include <unistd.h>

#include <filesystem>

#include "tests/gui/event_wait.h"
#include "app/gui/document.h"
#include "app/gui/graph_view.h"
#include "app/gui/main_window.h"
#include "app/gui/node_search_popup.h"
#include "app/gui/param_panel.h"
#include "nodes/graph_file.h"

namespace envy::gui {
namespace {

namespace fs = std::filesystem;
using namespace envy::nodes;

/// row.envy: env → sel, then blur1 … blur8 in one row, and sel.layers → blur8.layers: a long
/// wire past seven nodes, as in the demo graph. No Render node: nothing is evaluated.
class GraphEditorTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("envy-grapheditor-" + std::to_string(::getpid()));
        fs::create_directories(dir_);
        Graph g;
        g.addNode("envy.EnvMap", "env", {0, 0});
        g.addNode("envy.Select", "sel", {180, 0});
        for (int i = 1; i <= 8; ++i) g.addNode("envy.Blur", "blur" + std::to_string(i), {180.0 + 180 * i, 0});
        g.connect({"env", "envmap"}, {"sel", "envmap"});
        g.connect({"sel", "layers"}, {"blur8", "layers"});
        saveGraph(g.data(), (dir_ / "row.envy").string());
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }

    void SetUp() override {
        w_ = std::make_unique<MainWindow>();
        w_->resize(1200, 800);
        ASSERT_TRUE(w_->openFile(QString::fromStdString((dir_ / "row.envy").string()))) << w_->lastError().toStdString();
        w_->show();
        QApplication::setActiveWindow(w_.get());
        ASSERT_TRUE(waitFor([&] { return w_->isActiveWindow(); }));
        view_ = w_->findChild<GraphView*>();
        ASSERT_TRUE(view_);
        view_->setFocus(Qt::MouseFocusReason);
        ASSERT_TRUE(waitFor([&] { return view_->hasFocus(); }));
        QApplication::processEvents();  // the open's undo step closes
    }
    void TearDown() override { w_.reset(); }

    Graph& graph() { return w_->document().graph(); }
    GraphScene& scene() { return w_->graphScene(); }
    /// The viewport rectangle node \p id covers.
    QRect onScreen(const std::string& id) {
        return view_->mapFromScene(scene().nodeItem(id)->sceneBoundingRect()).boundingRect();
    }
    void key(int k, Qt::KeyboardModifiers m = Qt::NoModifier) {
        QTest::keyClick(view_, Qt::Key(k), m);
        QApplication::processEvents();  // one turn: one undo step
    }
    std::vector<std::string> ids() {
        std::vector<std::string> out;
        for (const auto& [id, n] : graph().data().nodes) out.push_back(id);
        return out;
    }

    static inline fs::path dir_;
    std::unique_ptr<MainWindow> w_;
    GraphView* view_ = nullptr;
};

// --- navigation -----------------------------------------------------------------------------

TEST_F(GraphEditorTest, OpeningAFileFramesEveryNode) {
    // The row is about 1800 units long, wider than the editor: framed, every node is in view.
    const QRect vp = view_->viewport()->rect();
    ASSERT_LT(vp.width(), 1800);
    for (const auto& [id, n] : graph().data().nodes) EXPECT_TRUE(vp.contains(onScreen(id))) << id;
    EXPECT_LT(view_->zoom(), 1.0);
}

TEST_F(GraphEditorTest, WheelZoomKeepsThePointUnderTheCursor) {
    const QPoint cursor(view_->viewport()->width() / 3, view_->viewport()->height() / 4);
    const QPointF before = view_->mapToScene(cursor);
    const double z = view_->zoom();
    QWheelEvent wheel(QPointF(cursor), QPointF(view_->viewport()->mapToGlobal(cursor)), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(view_->viewport(), &wheel);
    EXPECT_NEAR(view_->zoom(), z * 1.2, 1e-9);
    const QPointF after = view_->mapToScene(cursor);
    // Scroll positions are whole pixels: within half a pixel at the new zoom.
    EXPECT_NEAR(after.x(), before.x(), 0.51 / view_->zoom());
    EXPECT_NEAR(after.y(), before.y(), 0.51 / view_->zoom());
}

TEST_F(GraphEditorTest, MiddleDragPansTheView) {
    const QPoint a(200, 200), b(260, 150);
    const QPointF sceneAtA = view_->mapToScene(a);
    QTest::mousePress(view_->viewport(), Qt::MiddleButton, Qt::NoModifier, a);
    QMouseEvent move(QEvent::MouseMove, QPointF(b), Qt::NoButton, Qt::MiddleButton, Qt::NoModifier);
    QApplication::sendEvent(view_->viewport(), &move);
    QTest::mouseRelease(view_->viewport(), Qt::MiddleButton, Qt::NoModifier, b);
    // What was under the cursor followed it.
    const QPointF sceneAtB = view_->mapToScene(b);
    EXPECT_NEAR(sceneAtB.x(), sceneAtA.x(), 1.0 / view_->zoom());
    EXPECT_NEAR(sceneAtB.y(), sceneAtA.y(), 1.0 / view_->zoom());
    EXPECT_EQ(graph().data().findNode("env")->position, glm::dvec2(0, 0));  // nothing moved
}

TEST_F(GraphEditorTest, FFramesTheSelectionOrEverything) {
    scene().selectOnly({"blur8"});
    key(Qt::Key_F);
    EXPECT_EQ(view_->zoom(), 1.0);  // one node is not magnified
    const QPoint center = onScreen("blur8").center(), mid = view_->viewport()->rect().center();
    EXPECT_LE(std::abs(center.x() - mid.x()), 2);
    EXPECT_LE(std::abs(center.y() - mid.y()), 2);
    EXPECT_FALSE(view_->viewport()->rect().contains(onScreen("env")));
    scene().selectOnly({});
    key(Qt::Key_F);
    for (const auto& [id, n] : graph().data().nodes) EXPECT_TRUE(view_->viewport()->rect().contains(onScreen(id))) << id;
}

TEST_F(GraphEditorTest, AWireAlongTheRowRunsClearOfTheNodesItPasses) {
    const EdgeItem* e = scene().edges().at({"blur8", "layers"});
    const QPainterPath path = e->path();
    EXPECT_EQ(path.pointAtPercent(0), scene().nodeItem("sel")->outputPos("layers"));
    EXPECT_EQ(path.pointAtPercent(1), scene().nodeItem("blur8")->inputPos("layers"));
    for (int i = 1; i <= 7; ++i) {
        const QRectF box = scene().nodeItem("blur" + std::to_string(i))->sceneBoundingRect();
        for (int s = 0; s <= 400; ++s) ASSERT_FALSE(box.contains(path.pointAtPercent(s / 400.0))) << "behind blur" << i;
    }
    // Moving a node into the wire's lane re-routes it around the node.
    graph().setPosition("blur4", {900, 60});
    QApplication::processEvents();
    const QRectF moved = scene().nodeItem("blur4")->sceneBoundingRect();
    const QPainterPath rerouted = scene().edges().at({"blur8", "layers"})->path();
    for (int s = 0; s <= 400; ++s) ASSERT_FALSE(moved.contains(rerouted.pointAtPercent(s / 400.0)));
}

// --- Tab search -----------------------------------------------------------------------------

TEST_F(GraphEditorTest, TabSearchAddsTheChosenTypeAfterTheSelectedNode) {
    scene().selectOnly({"sel"});
    const size_t before = graph().data().nodes.size();
    key(Qt::Key_Tab);
    NodeSearchPopup* popup = view_->searchPopup();
    ASSERT_TRUE(popup->isVisible());
    ASSERT_TRUE(waitFor([&] { return popup->field()->hasFocus(); }));
    EXPECT_EQ(popup->list()->count(), int(graph().registry().types().size()));  // empty: every type
    QTest::keyClicks(popup->field(), "fill");
    EXPECT_EQ(popup->current(), "envy.FillIn");
    QTest::keyClick(popup->field(), Qt::Key_Return);
    QApplication::processEvents();
    EXPECT_FALSE(popup->isVisible());
    ASSERT_EQ(graph().data().nodes.size(), before + 1);
    std::string added;
    for (const auto& [id, n] : graph().data().nodes)
        if (n->type->id == "envy.FillIn") added = id;
    ASSERT_FALSE(added.empty());
    const Endpoint* src = graph().data().sourceOf({added, "layers"});
    ASSERT_TRUE(src);
    EXPECT_EQ(src->str(), "sel.layers");
    EXPECT_EQ(w_->document().selected(), added);
    // Adding and connecting is one undo step.
    ASSERT_TRUE(w_->document().undo());
    EXPECT_EQ(graph().data().nodes.size(), before);
    EXPECT_FALSE(graph().data().findNode(added));
}

TEST_F(GraphEditorTest, TabSearchEscapeAddsNothing) {
    const uint64_t rev = graph().revision();
    key(Qt::Key_Tab);
    QTest::keyClicks(view_->searchPopup()->field(), "blur");
    QTest::keyClick(view_->searchPopup()->field(), Qt::Key_Escape);
    QApplication::processEvents();
    EXPECT_FALSE(view_->searchPopup()->isVisible());
    EXPECT_EQ(graph().revision(), rev);
}

// --- copy, cut, paste, duplicate ------------------------------------------------------------

TEST_F(GraphEditorTest, CopyPutsTheSelectionsGraphFileOnTheClipboardAndPasteAddsIt) {
    scene().selectOnly({"env", "sel"});
    key(Qt::Key_C, Qt::ControlModifier);
    // The clipboard is graph-file text another window (or a text editor) can take.
    const GraphData part = parseGraph(QApplication::clipboard()->text().toStdString(), "clipboard", dir_.string());
    EXPECT_EQ(part.nodes.size(), 2u);
    ASSERT_EQ(part.connections().size(), 1u);
    EXPECT_EQ(part.connections()[0].to.str(), "sel.envmap");

    const std::vector<std::string> before = ids();
    key(Qt::Key_V, Qt::ControlModifier);
    ASSERT_EQ(graph().data().nodes.size(), before.size() + 2);
    ASSERT_TRUE(graph().data().findNode("env1") && graph().data().findNode("sel1"));
    EXPECT_EQ(graph().data().sourceOf({"sel1", "envmap"})->str(), "env1.envmap");
    EXPECT_EQ(graph().data().findNode("sel1")->position - graph().data().findNode("sel")->position, glm::dvec2(40, 40));
    EXPECT_EQ(scene().selectedIds(), (std::vector<std::string>{"env1", "sel1"}));
    // A second paste lands further on, with other ids.
    key(Qt::Key_V, Qt::ControlModifier);
    ASSERT_TRUE(graph().data().findNode("sel2"));
    EXPECT_EQ(graph().data().findNode("sel2")->position - graph().data().findNode("sel")->position, glm::dvec2(80, 80));
    // Each paste is one undo step.
    ASSERT_TRUE(w_->document().undo());
    ASSERT_TRUE(w_->document().undo());
    EXPECT_EQ(ids(), before);
    ASSERT_TRUE(w_->document().redo());
    EXPECT_TRUE(graph().data().findNode("env1") && graph().data().sourceOf({"sel1", "envmap"}));
}

TEST_F(GraphEditorTest, CutRemovesTheSelectionAndPasteBringsItBackInPlace) {
    const glm::dvec2 selAt = graph().data().findNode("sel")->position;
    scene().selectOnly({"env", "sel"});
    key(Qt::Key_X, Qt::ControlModifier);
    EXPECT_FALSE(graph().data().findNode("env") || graph().data().findNode("sel"));
    EXPECT_EQ(graph().data().nodes.size(), 8u);
    key(Qt::Key_V, Qt::ControlModifier);
    ASSERT_TRUE(graph().data().findNode("sel"));  // the ids are free again
    EXPECT_EQ(graph().data().findNode("sel")->position, selAt);
    EXPECT_EQ(graph().data().sourceOf({"sel", "envmap"})->str(), "env.envmap");
    EXPECT_FALSE(graph().data().sourceOf({"blur8", "layers"}));  // that wire left the selection
    ASSERT_TRUE(w_->document().undo());  // the paste
    ASSERT_TRUE(w_->document().undo());  // the cut
    EXPECT_EQ(graph().data().sourceOf({"blur8", "layers"})->str(), "sel.layers");
}

TEST_F(GraphEditorTest, CtrlDAndAltDDuplicateWithoutTouchingTheClipboard) {
    QApplication::clipboard()->setText("kept");
    scene().selectOnly({"env", "sel"});
    key(Qt::Key_D, Qt::ControlModifier);
    ASSERT_TRUE(graph().data().findNode("sel1"));
    EXPECT_EQ(graph().data().sourceOf({"sel1", "envmap"})->str(), "env1.envmap");
    EXPECT_EQ(scene().selectedIds(), (std::vector<std::string>{"env1", "sel1"}));
    key(Qt::Key_D, Qt::AltModifier);  // duplicates the duplicate (now selected)
    ASSERT_TRUE(graph().data().findNode("sel2"));
    EXPECT_EQ(graph().data().sourceOf({"sel2", "envmap"})->str(), "env2.envmap");
    EXPECT_EQ(QApplication::clipboard()->text(), "kept");
    ASSERT_TRUE(w_->document().undo());  // each duplicate is one step
    EXPECT_FALSE(graph().data().findNode("env2") || graph().data().findNode("sel2"));
    EXPECT_TRUE(graph().data().findNode("sel1"));
}

TEST_F(GraphEditorTest, CtrlCAndCtrlVInATextFieldStayTheFields) {
    scene().selectOnly({"env"});
    QApplication::processEvents();
    auto* field = qobject_cast<QLineEdit*>(w_->paramPanel().editor("file"));
    ASSERT_TRUE(field);
    field->setFocus(Qt::MouseFocusReason);
    ASSERT_TRUE(waitFor([&] { return field->hasFocus(); }));
    field->setText("sky.exr");
    field->selectAll();
    const uint64_t rev = graph().revision();
    QTest::keyClick(field, Qt::Key_C, Qt::ControlModifier);
    EXPECT_EQ(QApplication::clipboard()->text(), "sky.exr");  // the field's text, not the node
    QTest::keyClick(field, Qt::Key_V, Qt::ControlModifier);
    QApplication::processEvents();
    EXPECT_EQ(graph().revision(), rev);  // no node pasted
    EXPECT_EQ(graph().data().nodes.size(), 10u);
}

TEST_F(GraphEditorTest, PastingTextThatIsNoGraphFragmentChangesNothingAndSaysSo) {
    QString said;
    QObject::connect(&scene(), &GraphScene::message, [&](const QString& m) { said = m; });
    for (const char* text : {"hello", "{\"format\": \"envylight-graph\", \"version\": 1, \"nodes\": 3}"}) {
        QApplication::clipboard()->setText(text);
        const uint64_t rev = graph().revision();
        key(Qt::Key_V, Qt::ControlModifier);
        EXPECT_EQ(graph().revision(), rev);
        EXPECT_TRUE(said.startsWith("cannot paste")) << said.toStdString();
        EXPECT_TRUE(said.contains("clipboard")) << said.toStdString();
    }
}

TEST_F(GraphEditorTest, DeleteRemovesEveryNodeOfARubberBand) {
    scene().selectOnly({"blur1", "blur2"});
    key(Qt::Key_Delete);
    EXPECT_FALSE(graph().data().findNode("blur1") || graph().data().findNode("blur2"));
    ASSERT_TRUE(w_->document().undo());  // one step
    EXPECT_TRUE(graph().data().findNode("blur1") && graph().data().findNode("blur2"));
}

}  // namespace
}  // namespace envy::gui
