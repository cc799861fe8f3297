// The window's layout: the panes and their splitters, the default sizes (nodes/gui_layout.h),
// Window → Restore default layout, and the layout remembered between sessions in QSettings.
#include <QAction>
#include <QApplication>
#include <QEvent>
#include <QMenuBar>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QToolBar>

#include "app/gui/graph_view.h"
#include "app/gui/main_window.h"
#include "app/gui/split_viewer.h"
#include "app/gui/param_panel.h"
#include "app/gui/viewer.h"
#include "nodes/gui_layout.h"

namespace envy::gui {

using nodes::PaneMinimums;

namespace {

/// Where the layout is remembered. Tests point QSettings at a temporary folder first.
QSettings layoutSettings() { return QSettings("envyLight", "envylight-gui"); }

/// Applies the default sizes the first time the splitter has its real size (before the window
/// is shown and laid out, pixel sizes would be of a guessed area), unless a restored layout
/// removed it first.
class DefaultLayoutOnFirstResize : public QObject {
public:
    DefaultLayoutOnFirstResize(QSplitter* splitter, MainWindow* w) : QObject(splitter), window_(w) {
        setObjectName("envy-default-layout-pending");
        splitter->installEventFilter(this);
    }
    bool eventFilter(QObject*, QEvent* e) override {
        if (e->type() == QEvent::Resize) {
            window_->restoreDefaultLayout();
            deleteLater();
        }
        return false;
    }

private:
    MainWindow* window_;
};

/// The default window size: 1600×1000, or 90% of the screen where that is smaller.
QSize defaultWindowSize() {
    QSize s(1600, 1000);
    if (const QScreen* screen = QApplication::primaryScreen()) {
        const QSize avail = screen->availableSize();
        s = s.boundedTo(QSize(avail.width() * 9 / 10, avail.height() * 9 / 10));
    }
    return s.expandedTo(QSize(640, 480));
}

}  // namespace

void MainWindow::buildPanes() {
    leftSplit_ = new QSplitter(Qt::Vertical);
    leftSplit_->setObjectName("viewer-graph");
    leftSplit_->addWidget(split_);  // the viewer and the map view side by side
    leftSplit_->addWidget(graphView_);
    viewer_->setMinimumSize(PaneMinimums::kViewerWidth, PaneMinimums::kViewerHeight);
    graphView_->setMinimumHeight(PaneMinimums::kGraphHeight);
    // A window resize goes mostly to the viewer.
    leftSplit_->setStretchFactor(0, 3);
    leftSplit_->setStretchFactor(1, 2);
    paramScroll_ = new QScrollArea;
    paramScroll_->setWidget(params_);
    paramScroll_->setWidgetResizable(true);
    paramScroll_->setMinimumWidth(PaneMinimums::kParamsWidth);
    mainSplit_ = new QSplitter(Qt::Horizontal);
    mainSplit_->setObjectName("left-params");
    mainSplit_->addWidget(leftSplit_);
    mainSplit_->addWidget(paramScroll_);
    mainSplit_->setStretchFactor(0, 1);
    mainSplit_->setStretchFactor(1, 0);
    for (QSplitter* s : {leftSplit_, mainSplit_}) {
        s->setChildrenCollapsible(false);  // a pane dragged against its minimum stops there
        for (int i = 0; i < s->count(); ++i) s->setCollapsible(i, false);
        s->setHandleWidth(6);
    }
    setCentralWidget(mainSplit_);
    resize(defaultWindowSize());
    new DefaultLayoutOnFirstResize(mainSplit_, this);
}

void MainWindow::buildWindowMenu() {
    QMenu* window = menuBar()->addMenu("&Window");
    window->addAction("&Restore default layout", this, [this] {
        restoreDefaultLayout();
        // The tool bars the user hid come back (only here: a tool bar the window shows only
        // while it is needed is not forced on at start).
        for (QToolBar* t : findChildren<QToolBar*>()) t->show();
    });
    // Every tool bar's show/hide toggle, listed when the menu opens (tool bars are added by
    // several parts of the window).
    QMenu* bars = window->addMenu("&Tool bars");
    connect(bars, &QMenu::aboutToShow, this, [this, bars] {
        bars->clear();
        for (QToolBar* t : findChildren<QToolBar*>()) bars->addAction(t->toggleViewAction());
    });
}

void MainWindow::restoreDefaultLayout() {
    const nodes::PaneSizes s = nodes::defaultPaneSizes(mainSplit_->width() - mainSplit_->handleWidth(),
                                                       mainSplit_->height() - leftSplit_->handleWidth());
    mainSplit_->setSizes({s.leftWidth, s.paramsWidth});
    leftSplit_->setSizes({s.viewerHeight, s.graphHeight});
}

void MainWindow::rememberLayout() {
    rememberLayout_ = true;
    QSettings settings = layoutSettings();
    if (!settings.contains("layout/splitter")) return;  // first session: the default layout
    restoreGeometry(settings.value("layout/geometry").toByteArray());
    restoreState(settings.value("layout/toolbars").toByteArray());
    const bool restored = mainSplit_->restoreState(settings.value("layout/splitter").toByteArray()) &&
                          leftSplit_->restoreState(settings.value("layout/left").toByteArray());
    if (!restored) return;  // unreadable (an older layout): the default one
    delete mainSplit_->findChild<QObject*>("envy-default-layout-pending", Qt::FindDirectChildrenOnly);
}

void MainWindow::saveLayout() const {
    if (!rememberLayout_) return;
    QSettings settings = layoutSettings();
    settings.setValue("layout/geometry", saveGeometry());
    settings.setValue("layout/toolbars", saveState());
    settings.setValue("layout/splitter", mainSplit_->saveState());
    settings.setValue("layout/left", leftSplit_->saveState());
}

}  // namespace envy::gui
