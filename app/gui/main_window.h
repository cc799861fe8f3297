#pragma once
/// \file The main window: viewer (top left), node graph (bottom left), parameters (right),
/// the frame slider and stroke tools in tool bars, the File menu, and the wiring between the
/// Document, the Preview and the views. Every graph or frame change re-requests the preview,
/// coalesced to one request per turn of the event loop.
#include <QMainWindow>
#include <QTimer>

#include <string>

#include "app/gui/preview.h"

class QAction;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QScrollArea;
class QSlider;
class QSpinBox;
class QSplitter;

namespace envy::gui {

class Document;
class EvalFeedback;
class GraphScene;
class GraphView;
class MapViewBar;
class ParamPanel;
class RenderDialog;
class SplitViewer;
class Viewer;
class ViewerBar;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    /// Loads \p path; on failure shows the error (file:line:col, node id), keeps the current
    /// graph and returns false. No confirmation is asked (the File menu asks first).
    bool openFile(const QString& path);
    /// Saves to \p path; on failure shows the error and returns false.
    bool saveFile(const QString& path);

    Document& document() { return *doc_; }
    GraphScene& graphScene() { return *scene_; }
    ParamPanel& paramPanel() { return *params_; }
    Viewer& viewer() { return *viewer_; }
    /// The render and map view side by side, and the map view's tool bar.
    SplitViewer& splitViewer() { return *split_; }
    MapViewBar& mapViewBar() { return *mapBar_; }
    Preview& preview() { return *preview_; }
    /// Progress bar, stale badge and Messages panel of the viewer's evaluation.
    EvalFeedback& feedback() { return *feedback_; }
    /// File → Render… (made on first use).
    RenderDialog& renderDialog();
    QDoubleSpinBox& brushRadius() { return *radius_; }
    /// The viewer's controls (app/gui/viewer_bar.h): channels, exposure, gamma, OCIO display,
    /// view and look, wipe, slots.
    ViewerBar& viewerBar() { return *viewerBar_; }
    QDoubleSpinBox& viewerExposure();
    QComboBox& viewerDisplay();
    QComboBox& viewerView();
    /// The last error shown in a message box or over the viewer ("" if none yet).
    const QString& lastError() const { return lastError_; }
    /// Milliseconds of the last evaluation shown (−1 before the first).
    double lastEvalMs() const { return lastEvalMs_; }
    /// The Graph revision the viewer's image or error was evaluated at (0 before the first).
    uint64_t shownRevision() const { return shownRevision_; }

    /// Appends a stroke to the selected stroke node's strokes (Select, TranslateHighlight,
    /// TranslateShadow).
    void addStroke(const QString& group, const QVector<QPointF>& points, double radius);
    /// Erases the selected node's stroke under image point \p at (within \p tolerance image
    /// pixels beyond its radius), one undo step; false (and a message) if none is there.
    bool eraseStrokeAt(QPointF at, double tolerance);
    /// Empties the selected node's strokes.
    void clearStrokes();
    /// Makes the selected node the viewed one (V).
    void viewSelected();
    /// Edit → Undo / Redo (Ctrl+Z, Ctrl+Shift+Z): one step per user action.
    void undo();
    void redo();

    /// True when the viewer shows the evaluation of the graph's current revision (an image,
    /// an error, or that there is nothing to view) and no evaluation is running.
    bool evaluationSettled() const;

    /// Hook for the map views (app/gui/view_options.cpp): how the viewer draws an EnvMap
    /// output ("latlong" or "hemispheres") and which layers of a Layers output it shows
    /// ("fg", "bg" or "sum"); "" leaves either as it is. Returns "" or why it is refused.
    /// Given by `envylight-gui --map-view / --layer` (nodes/gui_args.h).
    QString setViewOptions(const std::string& mapView, const std::string& layer);

    /// The window's layout (app/gui/window_layout.cpp, sizes from nodes/gui_layout.h): the
    /// default pane sizes for the window's current size (also Window → Restore default layout).
    void restoreDefaultLayout();
    /// Restores the layout the last session saved (QSettings "envyLight/envylight-gui"), and
    /// saves it when this window closes. Without this call settings are neither read nor
    /// written (screenshots and tests get the default layout).
    void rememberLayout();
    /// The splitters between the parameter panel and the rest, and the viewer and the graph.
    QSplitter& mainSplitter() { return *mainSplit_; }
    QSplitter& leftSplitter() { return *leftSplit_; }
    QScrollArea& paramScroll() { return *paramScroll_; }

protected:
    void closeEvent(QCloseEvent* e) override;

private:
    /// The panes and splitters (window_layout.cpp).
    void buildPanes();
    void buildWindowMenu();
    void saveLayout() const;
    /// Application-wide shortcuts (app/gui/app_shortcuts.h) for the menu actions.
    void installAppShortcuts();
    void buildMenus();
    void buildToolBars();
    void updateTitle();
    void updateFrameRange();
    void scheduleUpdate();
    void updatePreview();
    void updateStrokeOverlay();
    void onPreview(const PreviewUpdate& u);
    void showError(const QString& title, const QString& text);
    void status(const QString& text);
    /// True if there are no unsaved changes, or the user saved them or chose to drop them
    /// (app/gui/unsaved_prompt.h: Save, the default, / Discard / Cancel).
    bool settleUnsavedChanges();
    void onOpen();
    bool onSave();
    bool onSaveAs();
    void onNew();

    Document* doc_;
    Preview* preview_;
    GraphScene* scene_;
    GraphView* graphView_;
    ParamPanel* params_;
    Viewer* viewer_;
    MapViewBar* mapBar_;
    SplitViewer* split_;  ///< holds viewer_ and the map view
    QSplitter* mainSplit_ = nullptr;
    QSplitter* leftSplit_ = nullptr;
    QScrollArea* paramScroll_ = nullptr;
    bool rememberLayout_ = false;
    QSlider* frameSlider_;
    QSpinBox* frameBox_;
    QDoubleSpinBox* radius_;
    QAction* undo_;
    QAction* redo_;
    ViewerBar* viewerBar_;
    QLabel* evalLabel_;
    EvalFeedback* feedback_;
    RenderDialog* renderDialog_ = nullptr;
    QTimer updateTimer_;
    QString lastError_;
    double lastEvalMs_ = -1;
    uint64_t shownRevision_ = 0;
};

}  // namespace envy::gui
