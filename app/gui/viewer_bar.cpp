#include "app/gui/viewer_bar.h"

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QMainWindow>
#include <QMenuBar>
#include <QSignalBlocker>
#include <QTimer>
#include <QToolBar>

#include <algorithm>
#include <cmath>

#include "app/gui/compare_preview.h"
#include "app/gui/document.h"
#include "app/gui/graph_view.h"
#include "app/gui/preview.h"
#include "app/gui/viewer.h"

namespace envy::gui {

using namespace envy::nodes;

namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }

const char* kChannelLabels[] = {"RGB", "R", "G", "B", "Luminance"};

/// The first Image output of node \p id, "" if it has none.
std::string imageOutputOf(const GraphData& g, const std::string& id) {
    if (const Node* n = g.findNode(id))
        for (const PortSpec& p : n->type->outputs)
            if (p.type == PortType::Image) return p.name;
    return {};
}

}  // namespace

ViewerBar::ViewerBar(QMainWindow& window, Document& doc, Preview& preview, Viewer& viewer, QWidget& graphView,
                     QDoubleSpinBox& brush)
    : QObject(&window), doc_(doc), preview_(preview), viewer_(viewer), graphView_(graphView), brush_(brush) {
    compare_ = new ComparePreview(preview_, this);
    buildBar(window);
    buildMenu(window);
    connect(compare_, &ComparePreview::updated, this, [this](const PreviewUpdate& u) {
        if (!viewer_.wipe().on) return;
        viewer_.setCompareImage(u.image);
        if (!u.error.isEmpty()) emit message("Wipe B: " + u.error.section('\n', 0, 0));
    });
    connect(&doc_, &Document::nodesChanged, this, [this] {
        slots_.forgetMissing(doc_.graph().data());
        fillWipeInputs();
    });
    connect(&doc_, &Document::viewerStateLoaded, this, [this] {
        // Said after the window's "Opened …", which would cover it.
        if (const QString why = applyState(doc_.viewerState()); !why.isEmpty())
            QTimer::singleShot(0, this, [this, why] { emit message(why); });
    });
    doc_.setViewerState(state());
}

ViewerBar::~ViewerBar() { compare_->cancel(); }

void ViewerBar::buildBar(QMainWindow& window) {
    // The viewer's colour management (docs/color-management.md) — what a compositor's viewer
    // offers over the OCIO config — and the wipe.
    window.addToolBarBreak();  // a row of its own: it is as wide as a compositor's viewer bar
    QToolBar* bar = window.addToolBar("Viewer");
    bar->setObjectName("viewer");
    channels_ = new QComboBox;
    for (const char* c : kChannelLabels) channels_->addItem(c);
    channels_->setToolTip("channels shown: RGB, one channel as grey, or the luminance (R, G, B, Y)");
    bar->addWidget(channels_);
    bar->addWidget(new QLabel(" Exposure "));
    exposure_ = new QDoubleSpinBox;
    exposure_->setRange(-kViewerExposureLimit, kViewerExposureLimit);
    exposure_->setSingleStep(0.25);
    exposure_->setDecimals(2);
    exposure_->setSuffix(" stops");
    exposure_->setKeyboardTracking(false);
    exposure_->setToolTip("the image is multiplied by 2^exposure before the display transform");
    bar->addWidget(exposure_);
    bar->addWidget(new QLabel(" Gamma "));
    gamma_ = new QDoubleSpinBox;
    gamma_->setRange(kViewerGammaMin, kViewerGammaMax);
    gamma_->setSingleStep(0.1);
    gamma_->setDecimals(2);
    gamma_->setValue(1.0);
    gamma_->setKeyboardTracking(false);
    gamma_->setToolTip("display values v are shown as v^(1/gamma), after the view");
    bar->addWidget(gamma_);
    bar->addWidget(new QLabel(" Display "));
    display_ = new QComboBox;
    for (const std::string& d : preview_.displays()) display_->addItem(qs(d));
    display_->setCurrentText(qs(preview_.display()));
    bar->addWidget(display_);
    bar->addWidget(new QLabel(" View "));
    view_ = new QComboBox;
    bar->addWidget(view_);
    bar->addWidget(new QLabel(" Look "));
    look_ = new QComboBox;
    look_->setToolTip("an OCIO look of the config, applied before the view");
    bar->addWidget(look_);
    fillViews();
    fillLooks();
    bar->addSeparator();
    wipe_ = bar->addAction("Wipe");
    wipe_->setCheckable(true);
    wipe_->setShortcut(QKeySequence(Qt::Key_W));
    wipe_->setToolTip("A/B wipe (W): the shown node left of the line, B right of it; drag the line");
    bar->addWidget(new QLabel(" B "));
    wipeB_ = new QComboBox;
    wipeB_->setToolTip("the node compared with the shown one in the wipe");
    bar->addWidget(wipeB_);
    fillWipeInputs();

    auto apply = [this] { applyControls(); };
    connect(exposure_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, apply);
    connect(gamma_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, apply);
    connect(channels_, qOverload<int>(&QComboBox::activated), this, apply);
    connect(display_, qOverload<int>(&QComboBox::activated), this, [this] {
        fillViews();
        applyControls();
    });
    connect(view_, qOverload<int>(&QComboBox::activated), this, apply);
    connect(look_, qOverload<int>(&QComboBox::activated), this, apply);
    connect(wipe_, &QAction::toggled, this, [this](bool on) { setWipeOn(on); });
    connect(wipeB_, qOverload<int>(&QComboBox::activated), this, [this] { refreshCompare(); });
}

void ViewerBar::buildMenu(QMainWindow& window) {
    QMenu* menu = window.menuBar()->addMenu("&Viewer");
    // F is Nuke's "fit" in both panes: with the focus in the node graph it frames the nodes
    // (one application-wide shortcut, so the two never make the key ambiguous and dead).
    menu->addAction("&Fit (in the node graph: frame the nodes)", &viewer_, [this] {
        for (QWidget* w = QApplication::focusWidget(); w; w = w->parentWidget())
            if (auto* graph = qobject_cast<GraphView*>(w)) return graph->frameSelection();
        viewer_.fit();
    }, QKeySequence(Qt::Key_F));
    // Numpad 1 as in Nuke; the plain 1 is slot 1.
    QAction* one = menu->addAction("&1:1 (one image pixel per screen pixel)", &viewer_, [this] { viewer_.oneToOne(); });
    // Keypad 1 reads as End with Num Lock off: both do it.
    one->setShortcuts({QKeySequence(Qt::KeypadModifier | Qt::Key_1), QKeySequence(Qt::KeypadModifier | Qt::Key_End),
                       QKeySequence("Ctrl+0")});
    auto zoom = [this](double f) { viewer_.zoomAbout(QPointF(viewer_.width() / 2.0, viewer_.height() / 2.0), f); };
    QAction* in = menu->addAction("Zoom &in", &viewer_, [zoom] { zoom(2.0); });
    in->setShortcuts({QKeySequence(Qt::Key_Plus), QKeySequence(Qt::Key_Equal)});
    menu->addAction("Zoom &out", &viewer_, [zoom] { zoom(0.5); }, QKeySequence(Qt::Key_Minus));
    menu->addSeparator();
    QMenu* channels = menu->addMenu("&Channels");
    const Qt::Key keys[] = {Qt::Key_unknown, Qt::Key_R, Qt::Key_G, Qt::Key_B, Qt::Key_Y};
    channels->addAction("RGB", this, [this] { toggleChannels(DisplayChannels::RGB); });
    for (int c = 1; c < 5; ++c)
        channels->addAction(kChannelLabels[c], this, [this, c] { toggleChannels(DisplayChannels(c)); }, QKeySequence(keys[c]));
    menu->addAction(wipe_);
    menu->addSeparator();
    QMenu* slotMenu = menu->addMenu("Input &slots");
    for (int n = 1; n <= ViewerSlots::kCount; ++n)
        slotMenu->addAction(QString("Slot %1").arg(n), this, [this, n] { pressSlot(n); }, QKeySequence(Qt::Key_0 + n));
    menu->addSeparator();
    menu->addAction("S&maller brush", this, [this] { scaleBrush(1 / 1.25); }, QKeySequence(Qt::Key_BracketLeft));
    menu->addAction("&Larger brush", this, [this] { scaleBrush(1.25); }, QKeySequence(Qt::Key_BracketRight));
}

void ViewerBar::fillViews() {
    const QSignalBlocker block(view_);
    const QString keep = view_->currentText();
    view_->clear();
    for (const std::string& v : preview_.views(display_->currentText().toStdString())) view_->addItem(qs(v));
    // The chosen view if this display has it, else the display's default (the first).
    if (view_->findText(keep) >= 0) view_->setCurrentText(keep);
    else if (view_->findText(qs(preview_.view())) >= 0 && display_->currentText() == qs(preview_.display()))
        view_->setCurrentText(qs(preview_.view()));
}

void ViewerBar::fillLooks() {
    const QSignalBlocker block(look_);
    const QString keep = look_->currentData().toString();
    look_->clear();
    look_->addItem("None", QString());
    try {
        for (const std::string& l : DisplayTransform(preview_.displaySettings()).looks()) look_->addItem(qs(l), qs(l));
    } catch (const std::exception&) {
        // No config: only "None"; the preview already says why images cannot be shown.
    }
    look_->setCurrentIndex(std::max(0, look_->findData(keep)));
}

void ViewerBar::fillWipeInputs() {
    const QSignalBlocker block(wipeB_);
    const QString keep = wipeB_->currentText();
    wipeB_->clear();
    for (const std::string& id : doc_.graph().data().dataFlowOrder())
        if (!imageOutputOf(doc_.graph().data(), id).empty()) wipeB_->addItem(qs(id));
    if (wipeB_->findText(keep) >= 0) wipeB_->setCurrentText(keep);
}

ViewerState ViewerBar::state() const {
    ViewerState s;
    s.display = display_->currentText().toStdString();
    s.view = view_->currentText().toStdString();
    s.look = look_->currentData().toString().toStdString();
    s.exposure = exposure_->value();
    s.gamma = gamma_->value();
    s.channels = DisplayChannels(std::max(0, channels_->currentIndex()));
    return s;
}

void ViewerBar::showControls(const ViewerState& s) {
    const QSignalBlocker b1(exposure_), b2(gamma_), b3(display_), b4(channels_), b5(look_);
    exposure_->setValue(s.exposure);
    gamma_->setValue(s.gamma);
    channels_->setCurrentIndex(int(s.channels));
    display_->setCurrentText(qs(preview_.display()));
    fillViews();
    view_->setCurrentText(qs(preview_.view()));
    fillLooks();
    look_->setCurrentIndex(std::max(0, look_->findData(qs(s.look))));
}

void ViewerBar::applyControls() {
    const ViewerState want = state();
    if (const QString why = preview_.setDisplay(displaySettingsOf(want, preview_.displaySettings().config)); !why.isEmpty()) {
        emit message(why);  // the old settings stay; the controls show them again
        showControls(viewerStateOf(preview_.displaySettings()));
        return;
    }
    doc_.setViewerState(want);
    emit displayChanged();  // the evaluator has the image cached: only the display changes
    refreshCompare();
}

QString ViewerBar::applyState(const ViewerState& s) {
    // A graph saved on another machine may name what this config lacks: drop the look, then
    // the view, then the display, until the config takes it, and say what was dropped.
    ViewerState tryState = s;
    QString first;
    const std::string config = preview_.displaySettings().config;
    for (int step = 0; step < 4; ++step) {
        const QString why = preview_.setDisplay(displaySettingsOf(tryState, config));
        if (why.isEmpty()) break;
        if (first.isEmpty()) first = why;
        if (step == 0) tryState.look.clear();
        else if (step == 1) tryState.view.clear();
        else if (step == 2) tryState.display.clear();
    }
    showControls(viewerStateOf(preview_.displaySettings()));
    doc_.setViewerState(state());
    emit displayChanged();
    refreshCompare();
    if (first.isEmpty()) return {};
    return "The graph's viewer settings do not fit this OCIO config (" + first.section('\n', 0, 0) +
           "); the config's default is used instead.";
}

void ViewerBar::toggleChannels(DisplayChannels c) {
    const int next = channels_->currentIndex() == int(c) ? 0 : int(c);
    channels_->setCurrentIndex(next);
    applyControls();
}

void ViewerBar::scaleBrush(double factor) {
    const double r = std::clamp(std::round(brush_.value() * factor * 100) / 100, brush_.minimum(), brush_.maximum());
    brush_.setValue(r);
    emit message(QString("Brush radius %1 px").arg(r));
}

void ViewerBar::pressSlot(int n) {
    QWidget* focus = QApplication::focusWidget();
    const bool graphFocused = focus && (focus == &graphView_ || graphView_.isAncestorOf(focus));
    const std::string selected = doc_.selected();
    if (slotKeyAction(graphFocused, !selected.empty()) == SlotKey::AssignAndShow) {
        slots_.assign(n, selected);
        doc_.setViewed(selected);
        emit message(QString("Slot %1: %2").arg(n).arg(qs(selected)));
        return;
    }
    const std::string id = slots_.at(n);
    if (id.empty())
        return emit message(QString("Slot %1 is empty: select a node in the node graph and press %1 there to fill it").arg(n));
    // Selecting it too, since the viewer shows the selected node's image first.
    doc_.select(id);
    doc_.setViewed(id);
    emit message(QString("Slot %1: %2").arg(n).arg(qs(id)));
}

void ViewerBar::setWipeOn(bool on) {
    Wipe w = viewer_.wipe();
    w.on = on;
    viewer_.setWipe(w);
    if (!on) {
        compare_->cancel();
        viewer_.setCompareImage({});
        return;
    }
    if (wipeB_->count() == 0) {
        emit message("Wipe: the graph has no other node with an image to compare with");
    } else if (wipeB_->currentText().isEmpty() || wipeB_->currentText() == qs(doc_.shownOutput().first)) {
        // B: a slot's node other than A if there is one, else another image node.
        const std::string a = doc_.shownOutput().first;
        for (int n = 1; n <= ViewerSlots::kCount; ++n)
            if (const std::string& id = slots_.at(n); !id.empty() && id != a && wipeB_->findText(qs(id)) >= 0) {
                wipeB_->setCurrentText(qs(id));
                break;
            }
        if (wipeB_->currentText() == qs(a))
            for (int i = 0; i < wipeB_->count(); ++i)
                if (wipeB_->itemText(i) != qs(a)) {
                    wipeB_->setCurrentIndex(i);
                    break;
                }
    }
    refreshCompare();
}

void ViewerBar::refreshCompare() {
    if (!viewer_.wipe().on) return;
    const std::string b = wipeB_->currentText().toStdString();
    Wipe w = viewer_.wipe();
    w.a = doc_.shownOutput().first;
    w.b = b;
    viewer_.setWipe(w);
    const std::string out = imageOutputOf(doc_.graph().data(), b);
    if (out.empty()) return viewer_.setCompareImage({});
    compare_->request(doc_.graph(), b, out, doc_.frame());
}

}  // namespace envy::gui
