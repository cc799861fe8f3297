// The window's shell as a new user meets it (issue 10, "Found when tried as a new user
// would"): shortcuts that work wherever the focus is, a parameter panel that fits, the
// unsaved-changes prompt, the layout, and --screenshot. The real window on the offscreen
// platform, driven through key and mouse events; results read from the Graph, the files
// written and the pixels shown.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSlider>
#include <QSpinBox>
#include <QSplitter>
#include <QTest>
#include <QThread>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "tests/gui/event_wait.h"
#include "app/gui/document.h"
#include "app/gui/graph_view.h"
#include "app/gui/main_window.h"
#include "app/gui/param_panel.h"
#include "app/gui/screenshot.h"
#include "app/gui/unsaved_prompt.h"
#include "app/gui/viewer.h"
#include "nodes/color_swatch.h"
#include "nodes/graph_file.h"
#include "nodes/gui_layout.h"
#include "tests/gui/tiny_gui_graph.h"

namespace envy::gui {
namespace {

namespace fs = std::filesystem;
using namespace envy::nodes;

/// Runs \p act on the next modal widget once it is up (a message box or a dialog that
/// exec() shows), from inside its event loop; records its class name.
void onNextModal(std::function<void(QWidget*)> act, QString* seen = nullptr) {
    auto* timer = new QTimer;
    timer->setInterval(20);
    QObject::connect(timer, &QTimer::timeout, [timer, act, seen] {
        QWidget* m = QApplication::activeModalWidget();
        if (!m) return;
        timer->stop();
        timer->deleteLater();
        if (seen) *seen = m->metaObject()->className();
        act(m);
    });
    timer->start();
}

class ShellTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("envy-shell-" + std::to_string(::getpid()));
        testing::writeTinyGuiGraph(dir_);
        // The layout is remembered in QSettings: in a folder of the test's, never the user's.
        QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, QString::fromStdString((dir_ / "settings").string()));
        QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, QString::fromStdString((dir_ / "settings").string()));
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }

    void SetUp() override {
        w_ = std::make_unique<MainWindow>();
        ASSERT_TRUE(w_->openFile(path("graph.envy"))) << w_->lastError().toStdString();
        w_->show();
        QApplication::setActiveWindow(w_.get());
        ASSERT_TRUE(waitFor([&] { return w_->isActiveWindow(); }));
    }
    void TearDown() override { w_.reset(); }

    static QString path(const std::string& name) { return QString::fromStdString((dir_ / name).string()); }
    Graph& graph() { return w_->document().graph(); }
    double exposure() { return std::get<double>(graph().data().findNode("env")->param("exposure").constant()); }
    std::string envFile() { return std::get<std::string>(graph().data().findNode("env")->param("file").constant()); }
    glm::dvec3 tint() { return std::get<glm::dvec3>(graph().data().findNode("tint")->param("tint").constant()); }
    QAction* menuAction(const QString& text) {
        for (QAction* a : w_->menuBar()->findChildren<QAction*>())
            if (a->text() == text) return a;
        return nullptr;
    }
    /// Gives \p widget the keyboard focus, as a click on it would.
    void focus(QWidget* widget) {
        widget->setFocus(Qt::MouseFocusReason);
        ASSERT_TRUE(waitFor([&] { return widget->hasFocus(); })) << widget->metaObject()->className();
    }

    static inline fs::path dir_;
    std::unique_ptr<MainWindow> w_;
};

// --- shortcuts ------------------------------------------------------------------------------

TEST_F(ShellTest, UndoAndRedoKeysWorkWithTheFocusInEveryWidget) {
    w_->resize(1600, 1000);  // every tool bar widget shown, none in an overflow menu
    QApplication::processEvents();
    w_->document().select("env");
    ParamPanel& p = w_->paramPanel();
    auto* floatBox = qobject_cast<QDoubleSpinBox*>(p.editor("exposure"));
    auto* intBox = qobject_cast<QSpinBox*>(p.editor("face_res"));
    auto* pathField = qobject_cast<QLineEdit*>(p.editor("file"));
    ASSERT_TRUE(floatBox && intBox && pathField && p.editor("rotation"));
    auto* rotationBox = p.editor("rotation")->findChild<QDoubleSpinBox*>();
    ASSERT_TRUE(rotationBox);
    const std::vector<QWidget*> widgets = {floatBox, intBox, pathField, rotationBox, &w_->viewer(),
                                           w_->findChild<GraphView*>(), &w_->brushRadius(), &w_->viewerExposure(),
                                           &w_->viewerDisplay(), w_->findChild<QSlider*>()};
    double value = exposure();
    for (QWidget* widget : widgets) {
        ASSERT_TRUE(widget);
        SCOPED_TRACE(widget->metaObject()->className());
        graph().setParam("env", "exposure", value + 1);
        QApplication::processEvents();  // the step closes
        focus(widget);
        QTest::keyClick(widget, Qt::Key_Z, Qt::ControlModifier);
        EXPECT_EQ(exposure(), value) << "Ctrl+Z did not undo";
        QTest::keyClick(widget, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        EXPECT_EQ(exposure(), value + 1) << "Ctrl+Shift+Z did not redo";
        value += 1;
    }
}

TEST_F(ShellTest, CtrlZAfterTypingAValueUndoesIt) {
    w_->document().select("env");
    const double before = exposure();
    auto* box = qobject_cast<QDoubleSpinBox*>(w_->paramPanel().editor("exposure"));
    ASSERT_TRUE(box);
    focus(box);
    box->selectAll();
    QTest::keyClicks(box, "2.5");
    QTest::keyClick(box, Qt::Key_Return);
    ASSERT_EQ(exposure(), 2.5);
    QApplication::processEvents();
    QTest::keyClick(box, Qt::Key_Z, Qt::ControlModifier);  // the focus still in the field
    EXPECT_EQ(exposure(), before);
    box = qobject_cast<QDoubleSpinBox*>(w_->paramPanel().editor("exposure"));
    EXPECT_EQ(box->value(), before);  // and the field shows it
}

TEST_F(ShellTest, SaveAsIsCtrlShiftSAndOpensTheSaveDialogFromATextField) {
    QAction* saveAs = menuAction("Save &As…");
    ASSERT_TRUE(saveAs);
    EXPECT_EQ(saveAs->shortcut(), QKeySequence("Ctrl+Shift+S"));
    w_->document().select("env");
    auto* field = qobject_cast<QLineEdit*>(w_->paramPanel().editor("file"));
    ASSERT_TRUE(field);
    focus(field);
    QString seen, title;
    onNextModal([&](QWidget* m) {
        title = m->windowTitle();
        m->close();
    }, &seen);
    QTest::keyClick(field, Qt::Key_S, Qt::ControlModifier | Qt::ShiftModifier);
    EXPECT_EQ(seen, "QFileDialog");
    EXPECT_EQ(title, "Save graph");
    EXPECT_EQ(envFile(), "sky.exr");  // the field took nothing
}

// --- the unsaved-changes prompt ----------------------------------------------------------------

TEST_F(ShellTest, TheUnsavedPromptOffersSaveDiscardCancelWithSaveTheDefault) {
    std::unique_ptr<QMessageBox> box(makeUnsavedPrompt(w_.get(), "graph.envy"));
    EXPECT_EQ(box->standardButtons(), QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    EXPECT_EQ(box->defaultButton(), box->button(QMessageBox::Save));
    EXPECT_EQ(box->escapeButton(), box->button(QMessageBox::Cancel));
    EXPECT_TRUE(box->text().contains("graph.envy"));
}

TEST_F(ShellTest, EnterInThePromptSavesAndCloses) {
    fs::copy_file(dir_ / "graph.envy", dir_ / "enter.envy", fs::copy_options::overwrite_existing);
    ASSERT_TRUE(w_->openFile(path("enter.envy")));
    graph().setParam("env", "exposure", 1.25);
    onNextModal([](QWidget* m) { QTest::keyClick(m, Qt::Key_Return); });
    EXPECT_TRUE(w_->close());
    EXPECT_FALSE(w_->isVisible());
    const GraphData saved = loadGraph((dir_ / "enter.envy").string());
    EXPECT_EQ(std::get<double>(saved.findNode("env")->param("exposure").constant()), 1.25);
}

TEST_F(ShellTest, CancelKeepsTheWindowAndDiscardDropsTheChanges) {
    fs::copy_file(dir_ / "graph.envy", dir_ / "cancel.envy", fs::copy_options::overwrite_existing);
    ASSERT_TRUE(w_->openFile(path("cancel.envy")));
    graph().setParam("env", "exposure", 2.0);
    onNextModal([](QWidget* m) { QTest::keyClick(m, Qt::Key_Escape); });
    EXPECT_FALSE(w_->close());
    EXPECT_TRUE(w_->isVisible());
    EXPECT_TRUE(w_->document().modified());
    onNextModal([](QWidget* m) { qobject_cast<QMessageBox*>(m)->button(QMessageBox::Discard)->click(); });
    EXPECT_TRUE(w_->close());
    const GraphData onDisk = loadGraph((dir_ / "cancel.envy").string());
    EXPECT_EQ(std::get<double>(onDisk.findNode("env")->param("exposure").constant()), 0.0);
}

// --- the parameter panel ------------------------------------------------------------------------

/// Whether \p w lies wholly inside the scroll area's visible part, at no less than its
/// minimum width.
bool shownWhole(QScrollArea& area, QWidget* w) {
    const QRect r(w->mapTo(area.viewport(), QPoint(0, 0)), w->size());
    return area.viewport()->rect().contains(r) && w->width() >= w->minimumSizeHint().width();
}

TEST_F(ShellTest, ATriplesThreeBoxesAndTheDescriptionFitAtTheDefaultWidth) {
    for (const QSize size : {QSize(1600, 1000), QSize(1280, 860), QSize(900, 640)}) {
        w_->resize(size);
        QApplication::processEvents();
        w_->restoreDefaultLayout();
        for (const auto& [node, param] : {std::pair<std::string, std::string>{"tint", "tint"}, {"env", "rotation"}}) {
            w_->document().select(node);
            QApplication::processEvents();
            SCOPED_TRACE(node + "." + param + " at " + std::to_string(size.width()));
            QScrollArea& area = w_->paramScroll();
            EXPECT_FALSE(area.horizontalScrollBar()->isVisible());
            const auto boxes = w_->paramPanel().editor(param)->findChildren<QDoubleSpinBox*>(QString(), Qt::FindDirectChildrenOnly);
            ASSERT_EQ(boxes.size(), 3);
            for (QDoubleSpinBox* b : boxes)
                EXPECT_TRUE(shownWhole(area, b)) << b->mapTo(area.viewport(), QPoint(0, 0)).x() << " w " << b->width() << " min "
                                                 << b->minimumSizeHint().width() << " viewport " << area.viewport()->width()
                                                 << " panel min " << w_->paramPanel().minimumSizeHint().width();
            // The node's description wraps inside the panel: all its lines are shown.
            QLabel* title = w_->paramPanel().findChild<QLabel*>();
            ASSERT_TRUE(title);
            EXPECT_TRUE(title->text().contains("per-channel") || title->text().contains(QString::fromStdString(node)));
            EXPECT_TRUE(shownWhole(area, title));
            EXPECT_GE(title->height(), title->heightForWidth(title->width()));
        }
    }
}

TEST_F(ShellTest, TheColourSwatchShowsTheColourAndItsPickerSetsIt) {
    w_->document().select("tint");
    QWidget* editor = w_->paramPanel().editor("tint");
    ASSERT_TRUE(editor);
    auto* swatch = editor->findChild<QToolButton*>("swatch");
    ASSERT_TRUE(swatch);
    const auto sw = swatchOf(tint());  // (1, 0.5, 0.25) in sRGB bytes
    EXPECT_TRUE(swatch->styleSheet().contains(QString("rgb(%1, %2, %3)").arg(sw[0]).arg(sw[1]).arg(sw[2]))) << swatch->styleSheet().toStdString();
    QTest::mouseClick(swatch, Qt::LeftButton);
    auto* picker = w_->findChild<QColorDialog*>("colour-picker");
    ASSERT_TRUE(picker);
    EXPECT_EQ(picker->currentColor(), QColor(sw[0], sw[1], sw[2]));
    picker->setCurrentColor(QColor(0, 255, 51));
    picker->accept();
    const glm::dvec3 expect = colourFromPicked({0, 255, 51}, 1.0);
    EXPECT_EQ(tint(), expect);
    EXPECT_NEAR(tint().z, srgbDecode(0.2), 1e-12);
    EXPECT_TRUE(swatch->styleSheet().contains("rgb(0, 255, 51)")) << swatch->styleSheet().toStdString();
}

TEST_F(ShellTest, BrowseSetsAPathRelativeInsideTheGraphsFolderElseAbsolute) {
    w_->document().select("env");
    QWidget* field = w_->paramPanel().editor("file");
    ASSERT_TRUE(field);
    auto* browse = field->parentWidget()->findChild<QPushButton*>("browse");
    ASSERT_TRUE(browse);
    EXPECT_EQ(browse->text(), "Browse…");
    fs::create_directories(dir_ / "maps");
    fs::copy_file(dir_ / "sky.exr", dir_ / "maps" / "sky2.exr", fs::copy_options::overwrite_existing);
    auto choose = [&](const fs::path& file) {
        browse->click();
        auto* dialog = w_->findChild<QFileDialog*>("browse-dialog");
        ASSERT_TRUE(dialog);
        dialog->selectFile(QString::fromStdString(file.string()));
        QMetaObject::invokeMethod(dialog, "accept", Qt::DirectConnection);  // as the Open button does
        QApplication::processEvents();
    };
    choose(dir_ / "maps" / "sky2.exr");
    EXPECT_EQ(envFile(), "maps/sky2.exr");
    const fs::path outside = fs::temp_directory_path() / ("envy-shell-outside-" + std::to_string(::getpid()) + ".exr");
    fs::copy_file(dir_ / "sky.exr", outside, fs::copy_options::overwrite_existing);
    choose(outside);
    EXPECT_EQ(envFile(), outside.string());
    fs::remove(outside);
}

TEST_F(ShellTest, EscapeCancelsATextEditAndASpinBoxEdit) {
    w_->document().select("env");
    auto* field = qobject_cast<QLineEdit*>(w_->paramPanel().editor("file"));
    ASSERT_TRUE(field);
    focus(field);
    field->selectAll();
    QTest::keyClicks(field, "typo.exr");
    QTest::keyClick(field, Qt::Key_Escape);
    EXPECT_EQ(field->text(), "sky.exr");
    w_->viewer().setFocus();  // the field loses the focus: nothing is applied
    QApplication::processEvents();
    EXPECT_EQ(envFile(), "sky.exr");
    // The same typed and confirmed is applied.
    focus(field);
    field->selectAll();
    QTest::keyClicks(field, "typo.exr");
    QTest::keyClick(field, Qt::Key_Return);
    EXPECT_EQ(envFile(), "typo.exr");

    auto* box = qobject_cast<QDoubleSpinBox*>(w_->paramPanel().editor("exposure"));
    ASSERT_TRUE(box);
    const double before = exposure();
    focus(box);
    box->selectAll();
    QTest::keyClicks(box, "7");
    QTest::keyClick(box, Qt::Key_Escape);
    QTest::keyClick(box, Qt::Key_Return);
    EXPECT_EQ(exposure(), before);
    EXPECT_EQ(box->value(), before);
}

// --- the layout ---------------------------------------------------------------------------------

TEST_F(ShellTest, TheDefaultLayoutGivesTheGraphRoomAndNoPaneCanVanish) {
    w_->resize(1600, 1000);
    QApplication::processEvents();
    w_->restoreDefaultLayout();
    QSplitter& main = w_->mainSplitter();
    QSplitter& left = w_->leftSplitter();
    const PaneSizes want = defaultPaneSizes(main.width() - main.handleWidth(), main.height() - left.handleWidth());
    EXPECT_EQ(main.sizes(), QList<int>({want.leftWidth, want.paramsWidth}));
    EXPECT_EQ(left.sizes(), QList<int>({want.viewerHeight, want.graphHeight}));
    EXPECT_GE(left.sizes()[1], 300);  // at 1600×1000 not a 70-px strip
    // Dragged as far as a splitter goes, every pane keeps its minimum.
    left.setSizes({5000, 0});
    main.setSizes({0, 5000});
    QApplication::processEvents();
    EXPECT_GE(left.sizes()[1], PaneMinimums::kGraphHeight);
    EXPECT_GE(main.sizes()[0], PaneMinimums::kViewerWidth);
    left.setSizes({0, 5000});
    main.setSizes({5000, 0});
    EXPECT_GE(left.sizes()[0], PaneMinimums::kViewerHeight);
    EXPECT_GE(main.sizes()[1], PaneMinimums::kParamsWidth);
    for (QSplitter* s : {&main, &left})
        for (int i = 0; i < s->count(); ++i) EXPECT_FALSE(s->isCollapsible(i));
    // Window → Restore default layout brings it back.
    QAction* restore = menuAction("&Restore default layout");
    ASSERT_TRUE(restore);
    QToolBar* bar = w_->findChild<QToolBar*>("viewer");
    ASSERT_TRUE(bar);
    bar->toggleViewAction()->trigger();  // Window → Tool bars → Display, unticked
    ASSERT_FALSE(bar->isVisible());
    restore->trigger();
    EXPECT_EQ(main.sizes(), QList<int>({want.leftWidth, want.paramsWidth}));
    EXPECT_EQ(left.sizes(), QList<int>({want.viewerHeight, want.graphHeight}));
    EXPECT_TRUE(bar->isVisible());
}

TEST_F(ShellTest, TheLayoutIsRememberedBetweenSessionsInTheTestsOwnSettings) {
    // The settings file is the test's, not the user's.
    const QString file = QSettings("envyLight", "envylight-gui").fileName();
    ASSERT_TRUE(file.startsWith(QString::fromStdString(dir_.string()))) << file.toStdString();
    QSettings("envyLight", "envylight-gui").clear();

    auto session = std::make_unique<MainWindow>();
    session->rememberLayout();  // nothing saved yet: the default
    session->resize(1300, 900);
    session->show();
    ASSERT_TRUE(waitFor([&] { return session->leftSplitter().height() > 0; }));
    QApplication::processEvents();
    session->leftSplitter().setSizes({300, 450});
    session->mainSplitter().setSizes({900, 380});
    QApplication::processEvents();
    const QList<int> left = session->leftSplitter().sizes(), main = session->mainSplitter().sizes();
    ASSERT_TRUE(session->close());
    session.reset();
    ASSERT_TRUE(fs::exists(file.toStdString()));

    auto next = std::make_unique<MainWindow>();
    next->rememberLayout();
    next->show();
    QApplication::processEvents();
    EXPECT_EQ(next->size(), QSize(1300, 900));
    EXPECT_EQ(next->leftSplitter().sizes(), left);
    EXPECT_EQ(next->mainSplitter().sizes(), main);
    // A window that does not remember (a screenshot, a test) writes nothing.
    const auto stamp = fs::last_write_time(file.toStdString());
    next->rememberLayout();
    next.reset();
    auto plain = std::make_unique<MainWindow>();
    plain->show();
    plain->close();
    EXPECT_EQ(fs::last_write_time(file.toStdString()), stamp);
}

// --- --screenshot -------------------------------------------------------------------------------

TEST_F(ShellTest, TheScreenshotShowsTheRenderAsAnIndependentEvaluationGivesIt) {
    MainWindow shot;
    GuiArgs args;
    args.graph = path("graph.envy").toStdString();
    args.width = 800;
    args.height = 600;
    args.frame = 2;
    args.selectNode = "tint";
    ASSERT_EQ(applyStartArgs(shot, args), "");
    EXPECT_EQ(shot.paramPanel().node(), "tint");
    QString error;
    const QImage png = captureWhenSettled(shot, &error);
    ASSERT_FALSE(png.isNull()) << error.toStdString();
    EXPECT_EQ(png.size(), QSize(800, 600));
    EXPECT_EQ(shot.document().frame(), 2);
    // Every pixel of the render, at its place in the window, as the Evaluator makes it.
    Evaluator ev;
    auto img = valueAs<ImageValue>(ev.evaluate(shot.document().graph().data(), "render", "image", 2));
    ASSERT_TRUE(img);
    const QImage expected = toDisplayImage(img->image(), DisplayTransform(DisplaySettings{}));
    ASSERT_EQ(expected.size(), QSize(24, 24));
    const Viewer& v = shot.viewer();
    int same = 0;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
            const QPoint at = v.mapTo(&shot, v.toWidget(QPointF(x + 0.5, y + 0.5)).toPoint());
            same += png.pixel(at) == expected.pixel(x, y);
        }
    EXPECT_EQ(same, 24 * 24);
    EXPECT_NE(expected.pixel(12, 8), expected.pixel(1, 23));  // and that is not a flat picture
}

TEST_F(ShellTest, AScreenshotOfAFailingGraphOrBadArgumentsSaysWhy) {
    std::ofstream(dir_ / "broken.envy") << std::ifstream(dir_ / "graph.envy").rdbuf();
    {
        MainWindow shot;
        GuiArgs args;
        args.graph = path("broken.envy").toStdString();
        ASSERT_EQ(applyStartArgs(shot, args), "");
        shot.document().graph().setParam("env", "file", std::string("missing.exr"));
        QString error;
        EXPECT_TRUE(captureWhenSettled(shot, &error).isNull());
        EXPECT_TRUE(error.contains("node 'env'")) << error.toStdString();
    }
    MainWindow shot;
    GuiArgs args;
    args.graph = path("graph.envy").toStdString();
    args.viewNode = "nope";
    EXPECT_EQ(applyStartArgs(shot, args), "--view nope: the graph has no node 'nope'");
    args.viewNode.clear();
    args.selectNode = "nada";
    EXPECT_EQ(applyStartArgs(shot, args), "--select nada: the graph has no node 'nada'");
    args.selectNode.clear();
    args.frame = 9;
    EXPECT_EQ(applyStartArgs(shot, args), "--frame 9: outside the graph's frames 1-3");
    args.frame.reset();
    args.graph = path("absent.envy").toStdString();
    EXPECT_TRUE(applyStartArgs(shot, args).contains("absent.envy"));
}

}  // namespace
}  // namespace envy::gui
