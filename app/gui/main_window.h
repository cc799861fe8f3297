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
class QSlider;
class QSpinBox;

namespace envy::gui {

class Document;
class GraphScene;
class GraphView;
class ParamPanel;
class Viewer;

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
    Preview& preview() { return *preview_; }
    QDoubleSpinBox& brushRadius() { return *radius_; }
    /// The viewer's colour controls: exposure in stops, OCIO display and view.
    QDoubleSpinBox& viewerExposure() { return *exposure_; }
    QComboBox& viewerDisplay() { return *display_; }
    QComboBox& viewerView() { return *view_; }
    /// The last error shown in a message box or over the viewer ("" if none yet).
    const QString& lastError() const { return lastError_; }
    /// Milliseconds of the last evaluation shown (−1 before the first).
    double lastEvalMs() const { return lastEvalMs_; }
    /// The Graph revision the viewer's image or error was evaluated at (0 before the first).
    uint64_t shownRevision() const { return shownRevision_; }

    /// Appends a stroke to the selected Select (or TranslateHighlight) node's strokes.
    void addStroke(const QString& group, const QVector<QPointF>& points, double radius);
    /// Empties the selected node's strokes.
    void clearStrokes();
    /// Makes the selected node the viewed one (V).
    void viewSelected();
    /// Edit → Undo / Redo (Ctrl+Z, Ctrl+Shift+Z): one step per user action.
    void undo();
    void redo();

protected:
    void closeEvent(QCloseEvent* e) override;

private:
    void buildMenus();
    void buildToolBars();
    void buildDisplayBar();
    /// Fills the view box with the views of the chosen display.
    void fillViews();
    /// Applies the display controls to the viewer and shows the current image through them.
    void applyDisplay();
    void updateTitle();
    void updateFrameRange();
    void scheduleUpdate();
    void updatePreview();
    void updateStrokeOverlay();
    void onPreview(const PreviewUpdate& u);
    void showError(const QString& title, const QString& text);
    void status(const QString& text);
    /// True if there are no unsaved changes or the user agrees to drop them.
    bool confirmDiscard();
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
    QSlider* frameSlider_;
    QSpinBox* frameBox_;
    QDoubleSpinBox* radius_;
    QAction* undo_;
    QAction* redo_;
    QDoubleSpinBox* exposure_;
    QComboBox* display_;
    QComboBox* view_;
    QLabel* evalLabel_;
    QTimer updateTimer_;
    QString lastError_;
    double lastEvalMs_ = -1;
    uint64_t shownRevision_ = 0;
};

}  // namespace envy::gui
