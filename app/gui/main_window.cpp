#include "app/gui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QSplitter>
#include <QStatusBar>
#include <QToolBar>

#include <nlohmann/json.hpp>

#include "app/gui/document.h"
#include "app/gui/eval_feedback.h"
#include "app/gui/messages_panel.h"
#include "app/gui/progress_bar.h"
#include "app/gui/render_dialog.h"
#include "app/gui/graph_view.h"
#include "app/gui/param_panel.h"
#include "app/gui/unsaved_prompt.h"
#include "app/gui/viewer.h"

namespace envy::gui {

using namespace envy::nodes;

namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }

/// The two stroke groups a drag on the viewer paints for a node of \p typeId (left, right
/// button), or empty names if the node takes no strokes from the viewer.
std::array<QString, 2> strokeGroupsOf(const std::string& typeId) {
    if (typeId == "envy.Select") return {"in", "out"};
    if (typeId == "envy.TranslateHighlight") return {"reference", "target"};
    return {};
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    doc_ = new Document(this);
    preview_ = new Preview(this);
    scene_ = new GraphScene(*doc_, this);
    graphView_ = new GraphView(scene_);
    params_ = new ParamPanel(*doc_);
    viewer_ = new Viewer;

    buildPanes();  // window_layout.cpp

    evalLabel_ = new QLabel;
    statusBar()->addPermanentWidget(evalLabel_);
    buildMenus();
    buildToolBars();
    feedback_ = new EvalFeedback(*preview_, *viewer_, *scene_, this);
    statusBar()->addPermanentWidget(feedback_->progressBar());
    addDockWidget(Qt::BottomDockWidgetArea, feedback_->messages());
    resizeDocks({feedback_->messages()}, {90}, Qt::Vertical);  // a few rows; the graph keeps its room
    feedback_->messages()->hide();  // until there is a message
    for (QAction* m : menuBar()->actions())  // Window → Messages shows a closed panel again
        if (m->menu() && m->text() == "&Window") m->menu()->addAction(feedback_->messages()->toggleViewAction());
    connect(feedback_->messages(), &MessagesPanel::nodeActivated, this, [this](const QString& id) { doc_->select(id.toStdString()); });
    connect(feedback_, &EvalFeedback::resumeRequested, this, [this] { updatePreview(); });

    updateTimer_.setSingleShot(true);
    updateTimer_.setInterval(0);
    connect(&updateTimer_, &QTimer::timeout, this, [this] {
        doc_->closeUndoStep();  // what this turn of the event loop changed is one undo step
        updatePreview();
    });
    connect(doc_, &Document::graphChanged, this, [this] {
        params_->refresh();
        scheduleUpdate();
    });
    connect(doc_, &Document::nodesChanged, this, [this] {
        if (!doc_->graph().data().findNode(params_->node())) params_->showNode("");
    });
    connect(doc_, &Document::fileStateChanged, this, [this] { updateTitle(); });
    connect(doc_, &Document::framesChanged, this, [this] { updateFrameRange(); });
    connect(doc_, &Document::frameChanged, this, [this](int f) {
        frameSlider_->setValue(f);
        frameBox_->setValue(f);
        params_->refresh();
        scheduleUpdate();
    });
    connect(doc_, &Document::selectionChanged, this, [this] {
        params_->showNode(doc_->selected());
        scheduleUpdate();
    });
    connect(doc_, &Document::viewedChanged, this, [this] { scheduleUpdate(); });
    connect(preview_, &Preview::updated, this, [this](const PreviewUpdate& u) { onPreview(u); });
    connect(scene_, &GraphScene::message, this, [this](const QString& m) { status(m); });
    connect(params_, &ParamPanel::message, this, [this](const QString& m) { status(m); });
    connect(viewer_, &Viewer::strokePainted, this,
            [this](const QString& g, const QVector<QPointF>& pts, double r) { addStroke(g, pts, r); });

    updateTitle();
    updateFrameRange();
    scheduleUpdate();
}

MainWindow::~MainWindow() {
    delete renderDialog_;  // cancels and joins a running render before the evaluator goes
    renderDialog_ = nullptr;
    preview_->cancel();
    // Views go before the document they observe.
    delete graphView_;
    graphView_ = nullptr;
    delete scene_;
    scene_ = nullptr;
}

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu("&File");
    file->addAction("&New", this, [this] { onNew(); }, QKeySequence::New);
    file->addAction("&Open…", this, [this] { onOpen(); }, QKeySequence::Open);
    file->addAction("&Save", this, [this] { onSave(); }, QKeySequence::Save);
    // Spelled out: QKeySequence::SaveAs and ::Redo are empty or differ on plain X11.
    file->addAction("Save &As…", this, [this] { onSaveAs(); }, QKeySequence("Ctrl+Shift+S"));
    file->addAction("&Render…", this, [this] { renderDialog().show(); }, QKeySequence(tr("Ctrl+R")));
    file->addSeparator();
    file->addAction("&Quit", this, [this] { close(); }, QKeySequence::Quit);

    QMenu* edit = menuBar()->addMenu("&Edit");
    undo_ = edit->addAction("&Undo", this, [this] { undo(); }, QKeySequence::Undo);
    redo_ = edit->addAction("&Redo", this, [this] { redo(); });
    redo_->setShortcuts({QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")});
    connect(edit, &QMenu::aboutToShow, this, [this] {
        undo_->setEnabled(doc_->canUndo());
        redo_->setEnabled(doc_->canRedo());
    });
    // Enabled again once the menu closes, so that the shortcuts never meet a stale disabled
    // action (undo() says when there is nothing to undo).
    connect(edit, &QMenu::aboutToHide, this, [this] {
        undo_->setEnabled(true);
        redo_->setEnabled(true);
    });

    edit->addSeparator();
    edit->addActions(graphView_->editActions());  // node copy/paste: only in the node editor

    QMenu* node = menuBar()->addMenu("&Node");
    node->addAction("&View selected", this, [this] { viewSelected(); }, QKeySequence(Qt::Key_V));
    // Delete and Backspace act only in the node graph, so they never remove a node while
    // the focus is on a parameter or the viewer.
    auto* del = new QAction("&Delete selected", this);
    del->setShortcuts({QKeySequence::Delete, QKeySequence(Qt::Key_Backspace)});
    del->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    connect(del, &QAction::triggered, this, [this] { scene_->removeSelected(); });
    graphView_->addAction(del);
    node->addAction(del);
    node->addAction("&Clear strokes", this, [this] { clearStrokes(); });

    buildWindowMenu();      // window_layout.cpp
    installAppShortcuts();  // app_shortcuts.cpp
}

RenderDialog& MainWindow::renderDialog() {
    if (!renderDialog_) renderDialog_ = new RenderDialog(*doc_, preview_->evaluator(), this);
    return *renderDialog_;
}

void MainWindow::undo() {
    if (!doc_->undo()) status("Nothing to undo");
}

void MainWindow::redo() {
    if (!doc_->redo()) status("Nothing to redo");
}

void MainWindow::buildToolBars() {
    QToolBar* strokes = addToolBar("Strokes");
    strokes->setObjectName("strokes");
    strokes->addWidget(new QLabel(" Brush radius "));
    radius_ = new QDoubleSpinBox;
    radius_->setRange(0.5, 100);
    radius_->setValue(6);
    radius_->setSuffix(" px");
    radius_->setToolTip("radius of the strokes painted on the viewer, in image pixels");
    strokes->addWidget(radius_);
    connect(radius_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double r) { viewer_->setBrushRadius(r); });
    viewer_->setBrushRadius(radius_->value());
    strokes->addAction("Clear strokes", this, [this] { clearStrokes(); });
    strokes->addAction("View", this, [this] { viewSelected(); })->setToolTip("show the selected node's image when nothing with an image is selected (V)");

    buildDisplayBar();

    QToolBar* time = new QToolBar("Frames");
    time->setObjectName("frames");
    addToolBar(Qt::BottomToolBarArea, time);
    time->addWidget(new QLabel(" Frame "));
    frameSlider_ = new QSlider(Qt::Horizontal);
    frameBox_ = new QSpinBox;
    time->addWidget(frameSlider_);
    time->addWidget(frameBox_);
    connect(frameSlider_, &QSlider::valueChanged, this, [this](int f) { doc_->setFrame(f); });
    connect(frameBox_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int f) { doc_->setFrame(f); });
}

void MainWindow::buildDisplayBar() {
    // The viewer's colour management (docs/color-management.md): what a compositor's viewer
    // offers over the OCIO config — an exposure in stops and the display and view.
    QToolBar* bar = addToolBar("Display");
    bar->setObjectName("display");
    bar->addWidget(new QLabel(" Exposure "));
    exposure_ = new QDoubleSpinBox;
    exposure_->setRange(-20, 20);
    exposure_->setSingleStep(0.25);
    exposure_->setDecimals(2);
    exposure_->setSuffix(" stops");
    exposure_->setKeyboardTracking(false);
    exposure_->setToolTip("the image is multiplied by 2^exposure before the display transform");
    bar->addWidget(exposure_);
    bar->addWidget(new QLabel(" Display "));
    display_ = new QComboBox;
    for (const std::string& d : preview_->displays()) display_->addItem(qs(d));
    display_->setCurrentText(qs(preview_->display()));
    bar->addWidget(display_);
    bar->addWidget(new QLabel(" View "));
    view_ = new QComboBox;
    bar->addWidget(view_);
    fillViews();
    connect(exposure_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double) { applyDisplay(); });
    connect(display_, qOverload<int>(&QComboBox::activated), this, [this](int) {
        fillViews();
        applyDisplay();
    });
    connect(view_, qOverload<int>(&QComboBox::activated), this, [this](int) { applyDisplay(); });
}

void MainWindow::fillViews() {
    const QSignalBlocker block(view_);
    const QString keep = view_->currentText();
    view_->clear();
    for (const std::string& v : preview_->views(display_->currentText().toStdString())) view_->addItem(qs(v));
    // The chosen view if this display has it, else the display's default (the first).
    if (view_->findText(keep) >= 0) view_->setCurrentText(keep);
    else if (view_->findText(qs(preview_->view())) >= 0 && display_->currentText() == qs(preview_->display()))
        view_->setCurrentText(qs(preview_->view()));
}

void MainWindow::applyDisplay() {
    DisplaySettings s = preview_->displaySettings();
    s.exposure = float(exposure_->value());
    s.display = display_->currentText().toStdString();
    s.view = view_->currentText().toStdString();
    if (const QString why = preview_->setDisplay(s); !why.isEmpty()) {
        status(why);  // the old settings stay; the controls show them again
        const DisplaySettings& old = preview_->displaySettings();
        const QSignalBlocker b1(exposure_), b2(display_);
        exposure_->setValue(old.exposure);
        display_->setCurrentText(qs(preview_->display()));
        fillViews();
        return;
    }
    updatePreview();  // the evaluator has the image cached: only the display changes
}

void MainWindow::updateFrameRange() {
    const FrameRange r = doc_->graph().data().frames;
    for (auto* w : {static_cast<QWidget*>(frameSlider_), static_cast<QWidget*>(frameBox_)}) w->blockSignals(true);
    frameSlider_->setRange(r.start, std::max(r.start, r.end));
    frameBox_->setRange(r.start, std::max(r.start, r.end));
    frameSlider_->setValue(doc_->frame());
    frameBox_->setValue(doc_->frame());
    for (auto* w : {static_cast<QWidget*>(frameSlider_), static_cast<QWidget*>(frameBox_)}) w->blockSignals(false);
}

void MainWindow::updateTitle() {
    const QString name = doc_->path().empty() ? QString("untitled") : QFileInfo(qs(doc_->path())).fileName();
    setWindowTitle(name + "[*] — envyLight");
    setWindowModified(doc_->modified());
}

void MainWindow::scheduleUpdate() {
    updateStrokeOverlay();  // at once: painting follows the selection without waiting a turn
    updateTimer_.start();
}

void MainWindow::updatePreview() {
    const auto [node, output] = doc_->shownOutput();
    if (node.empty()) {
        preview_->cancel();
        feedback_->idle();
        viewer_->setImage({});
        viewer_->setError("Nothing to view: select a node with an Image output (Render), or press V on one.");
        scene_->setFailedNode("");
        shownRevision_ = doc_->graph().revision();  // what the viewer says is this revision's
        return;
    }
    preview_->request(doc_->graph(), node, output, doc_->frame());
    feedback_->requested(doc_->graph().revision(), node, doc_->frame());
}

void MainWindow::updateStrokeOverlay() {
    const Node* n = doc_->graph().data().findNode(doc_->selected());
    const auto groups = n ? strokeGroupsOf(n->type->id) : std::array<QString, 2>{};
    if (groups[0].isEmpty()) return viewer_->clearStrokeGroups();
    const int i = n->type->paramIndex("strokes");
    const ParamValue v = sampleParam(n->type->params[size_t(i)], n->params[size_t(i)], doc_->frame());
    viewer_->setStrokeGroups(groups, std::get<JsonBlob>(v).json());
}

void MainWindow::onPreview(const PreviewUpdate& u) {
    feedback_->shown(u);
    lastEvalMs_ = u.milliseconds;
    shownRevision_ = u.revision;
    evalLabel_->setText(QString("%1: %2 ms").arg(u.node).arg(u.milliseconds, 0, 'f', 1));
    if (!u.error.isEmpty()) {
        lastError_ = u.error;
        viewer_->setError(u.error);
        scene_->setFailedNode(u.errorNode.toStdString());
        return;
    }
    viewer_->setError("");
    viewer_->setImage(u.image);
    scene_->setFailedNode("");
}

void MainWindow::addStroke(const QString& group, const QVector<QPointF>& points, double radius) {
    const Node* n = doc_->graph().data().findNode(doc_->selected());
    if (!n || n->type->paramIndex("strokes") < 0 || points.isEmpty()) return;
    const int i = n->type->paramIndex("strokes");
    nlohmann::json j = std::get<JsonBlob>(sampleParam(n->type->params[size_t(i)], n->params[size_t(i)], doc_->frame())).json();
    nlohmann::json pts = nlohmann::json::array();
    for (const QPointF& p : points) pts.push_back({p.x(), p.y()});
    j[group.toStdString()].push_back({{"points", pts}, {"radius", radius}});
    if (params_->node() != n->id) params_->showNode(n->id);
    if (params_->apply("strokes", JsonBlob(j))) status(QString("%1: added an '%2' stroke").arg(qs(n->id), group));
}

void MainWindow::clearStrokes() {
    const Node* n = doc_->graph().data().findNode(doc_->selected());
    if (!n || n->type->paramIndex("strokes") < 0) return status("Clear strokes: select a node with strokes (Select) first");
    if (params_->node() != n->id) params_->showNode(n->id);
    params_->apply("strokes", JsonBlob());
}

void MainWindow::viewSelected() {
    if (doc_->selected().empty()) return status("View: select a node first");
    doc_->setViewed(doc_->selected());
}

void MainWindow::status(const QString& text) { statusBar()->showMessage(text, 10000); }

void MainWindow::showError(const QString& title, const QString& text) {
    lastError_ = text;
    status(text.section('\n', 0, 0));
    // Not modal-blocking: the window (and tests) go on while the box is open.
    auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, this);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
}

bool MainWindow::openFile(const QString& path) {
    try {
        doc_->open(path.toStdString());
        graphView_->frameAllSoon();
        status(QString("Opened %1").arg(path));
        return true;
    } catch (const std::exception& e) {
        showError("Cannot open graph", QString("Cannot open %1; the current graph is kept.\n\n%2").arg(path, e.what()));
        return false;
    }
}

bool MainWindow::saveFile(const QString& path) {
    try {
        doc_->save(path.toStdString());
        status(QString("Saved %1").arg(path));
        return true;
    } catch (const std::exception& e) {
        showError("Cannot save graph", QString("Cannot save %1.\n\n%2").arg(path, e.what()));
        return false;
    }
}

bool MainWindow::settleUnsavedChanges() {
    if (!doc_->modified()) return true;
    const QString name = doc_->path().empty() ? QString("untitled") : QFileInfo(qs(doc_->path())).fileName();
    switch (askUnsavedChanges(this, name)) {
        case UnsavedChoice::Save: return onSave();  // a cancelled Save As or a failed save keeps the graph open
        case UnsavedChoice::Discard: return true;
        case UnsavedChoice::Cancel: break;
    }
    return false;
}

void MainWindow::onNew() {
    if (settleUnsavedChanges()) doc_->newGraph();
}

void MainWindow::onOpen() {
    if (!settleUnsavedChanges()) return;
    const QString path = QFileDialog::getOpenFileName(this, "Open graph", QString(), "envyLight graphs (*.envy);;All files (*)");
    if (!path.isEmpty()) openFile(path);
}

bool MainWindow::onSave() { return doc_->path().empty() ? onSaveAs() : saveFile(qs(doc_->path())); }

bool MainWindow::onSaveAs() {
    const QString path = QFileDialog::getSaveFileName(this, "Save graph", qs(doc_->path()), "envyLight graphs (*.envy)");
    return !path.isEmpty() && saveFile(path);
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (!settleUnsavedChanges()) return e->ignore();
    saveLayout();  // window_layout.cpp: only after rememberLayout()
    e->accept();
}

}  // namespace envy::gui
