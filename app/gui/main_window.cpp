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
#include "app/gui/map_view_bar.h"
#include "app/gui/param_panel.h"
#include "app/gui/split_viewer.h"
#include "app/gui/unsaved_prompt.h"
#include "app/gui/viewer.h"
#include "app/gui/viewer_bar.h"
#include "nodes/stroke_edit.h"

namespace envy::gui {

using namespace envy::nodes;

namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    doc_ = new Document(this);
    preview_ = new Preview(this);
    scene_ = new GraphScene(*doc_, this);
    graphView_ = new GraphView(scene_);
    params_ = new ParamPanel(*doc_);
    viewer_ = new Viewer;
    mapBar_ = new MapViewBar(this);
    split_ = new SplitViewer(*viewer_, *preview_, *mapBar_);  // the render beside its map (docs/gui.md)

    buildPanes();  // window_layout.cpp

    evalLabel_ = new QLabel;
    // Permanent, so status messages (left) never draw over the hover readout.
    statusBar()->addPermanentWidget(split_->readout(), 1);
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
    // Cancel stops the map view's evaluation too: it shares the evaluator, so a precompute it
    // started would go on and the render's next request would wait on it without progress.
    connect(feedback_->progressBar(), &ProgressBar::cancelRequested, this, [this] { split_->mapPreview().cancel(); });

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
    connect(viewer_, &Viewer::strokeEraseRequested, this, [this](QPointF at, double tol) { eraseStrokeAt(at, tol); });
    connect(viewerBar_, &ViewerBar::message, this, [this](const QString& m) { status(m); });
    connect(viewerBar_, &ViewerBar::displayChanged, this, [this] { updatePreview(); });

    updateTitle();
    updateFrameRange();
    scheduleUpdate();
}

MainWindow::~MainWindow() {
    split_->shutdown();  // the map's worker uses the Preview's evaluator
    delete viewerBar_;  // its wipe session runs on preview_'s evaluator: it stops first
    viewerBar_ = nullptr;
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
    // The map view's bar shares the first row with the short strokes bar: after the viewer bar
    // (a row of its own) its layer and overlay controls fell behind » even at 1600 px.
    addToolBar(mapBar_);

    viewerBar_ = new ViewerBar(*this, *doc_, *preview_, *viewer_, *graphView_, *radius_);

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

QDoubleSpinBox& MainWindow::viewerExposure() { return viewerBar_->exposure(); }
QComboBox& MainWindow::viewerDisplay() { return viewerBar_->display(); }
QComboBox& MainWindow::viewerView() { return viewerBar_->view(); }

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
    auto [node, output] = doc_->shownOutput();
    viewerBar_->refreshCompare();
    // A selected stroke node with no Render downstream to paint on: the viewer says so rather
    // than show another image that strokes could not be painted on.
    if (const Node* n = doc_->graph().data().findNode(doc_->selected()); n && takesStrokes(n->type->id))
        if (strokeCanvasOf(doc_->graph().data(), n->id, doc_->viewed()).render.empty()) node.clear();
    if (node.empty()) {
        preview_->cancel();
        feedback_->idle();
        viewer_->setImage({});
        const Node* n = doc_->graph().data().findNode(doc_->selected());
        viewer_->setError(n && takesStrokes(n->type->id)
                              ? qs(strokeCanvasOf(doc_->graph().data(), n->id, doc_->viewed()).error)
                              : "Nothing to view: select a node with an Image output (Render), or press V on one.");
        split_->clear("Nothing to view");
        scene_->setFailedNode("");
        shownRevision_ = doc_->graph().revision();  // what the viewer says is this revision's
        return;
    }
    // A selected stroke node is painted on a render of its own scene (nodes/view_plan.h).
    split_->request(doc_->graph(), node, output, doc_->selected(), doc_->frame());
    if (split_->plan().renderNode.empty()) feedback_->idle();  // the split viewer says why there is no render
    else feedback_->requested(doc_->graph().revision(), split_->plan().renderNode, doc_->frame());
}

void MainWindow::updateStrokeOverlay() {
    const Node* n = doc_->graph().data().findNode(doc_->selected());
    // Painting only where the strokes land: on the render the node feeds (Document::shownOutput).
    if (!n || !takesStrokes(n->type->id) || strokeCanvasOf(doc_->graph().data(), n->id, doc_->viewed()).render.empty())
        return viewer_->clearStrokeGroups();
    const auto groups = strokeGroupsOf(n->type->id);
    const int i = n->type->paramIndex("strokes");
    const ParamValue v = sampleParam(n->type->params[size_t(i)], n->params[size_t(i)], doc_->frame());
    viewer_->setStrokeGroups({qs(groups[0]), qs(groups[1])}, std::get<JsonBlob>(v).json());
}

void MainWindow::onPreview(const PreviewUpdate& u) {
    // A result that was on its way when the viewer moved to another node (or to none) is stale.
    if (u.node.toStdString() != split_->plan().renderNode) return;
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
    const nlohmann::json j = std::get<JsonBlob>(sampleParam(n->type->params[size_t(i)], n->params[size_t(i)], doc_->frame())).json();
    std::vector<Vec2> pts;
    for (const QPointF& p : points) pts.emplace_back(float(p.x()), float(p.y()));
    const QString id = qs(n->id);  // n goes when the parameter is set (nodes are copied on write)
    // §3.3: the strokes belong to the frame they are drawn on (the node's `frame`).
    std::optional<int> setFrame;
    if (const int f = n->type->paramIndex("frame"); f >= 0) {
        const int frameParam = std::get<int>(sampleParam(n->type->params[size_t(f)], n->params[size_t(f)], doc_->frame()));
        const StrokeFramePlan plan = strokeFrameForPaint(j, frameParam, doc_->graph().data().frames.start, doc_->frame());
        if (!plan.refusal.empty()) return status(QString("%1: %2").arg(id, qs(plan.refusal)));
        setFrame = plan.setFrame;
    }
    if (params_->node() != n->id) params_->showNode(n->id);
    if (setFrame) params_->apply("frame", *setFrame);  // the same undo step as the stroke (one turn)
    if (params_->apply("strokes", JsonBlob(withStroke(j, group.toStdString(), pts, radius))))
        status(QString("%1: added an '%2' stroke").arg(id, group));
}

bool MainWindow::eraseStrokeAt(QPointF at, double tolerance) {
    const Node* n = doc_->graph().data().findNode(doc_->selected());
    if (!n || !takesStrokes(n->type->id)) return false;
    const int i = n->type->paramIndex("strokes");
    const nlohmann::json j = std::get<JsonBlob>(sampleParam(n->type->params[size_t(i)], n->params[size_t(i)], doc_->frame())).json();
    const auto hit = strokeUnder(j, strokeGroupsOf(n->type->id), Vec2(float(at.x()), float(at.y())), float(tolerance));
    if (!hit) {
        status(QString("%1: no stroke under the cursor to erase").arg(qs(n->id)));
        return false;
    }
    const QString id = qs(n->id);
    if (params_->node() != n->id) params_->showNode(n->id);
    if (!params_->apply("strokes", JsonBlob(withoutStroke(j, *hit)))) return false;
    status(QString("%1: erased '%2' stroke %3").arg(id, qs(hit->group)).arg(hit->index + 1));
    return true;
}

void MainWindow::clearStrokes() {
    const Node* n = doc_->graph().data().findNode(doc_->selected());
    if (!n || n->type->paramIndex("strokes") < 0) return status("Clear strokes: select a node with strokes (Select, TranslateHighlight, TranslateShadow) first");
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
