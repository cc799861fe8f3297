#pragma once
/// \file The viewer's controls, as a compositor's viewer has them: the Viewer tool bar (channels,
/// exposure, gamma, OCIO display, view and look, wipe and its B input) and the Viewer menu
/// with its keys (fit F, 1:1 numpad 1, zoom + and −, channels R G B Y, wipe W, input slots
/// 1–9, brush [ and ]). The settings are saved with the graph (Document::viewerState, the
/// file's `viewer` block) and restored when a graph is opened. The logic lives in nodes/
/// (viewer_state, viewer_transform, viewer_compare); this is the wiring. docs/gui.md, "Viewer".
#include <QObject>
#include <QString>

#include "nodes/viewer_compare.h"
#include "nodes/viewer_state.h"

class QAction;
class QComboBox;
class QDoubleSpinBox;
class QMainWindow;
class QWidget;

namespace envy::gui {

class ComparePreview;
class Document;
class Preview;
class Viewer;

class ViewerBar : public QObject {
    Q_OBJECT
public:
    /// Adds the tool bar and the menu to \p window. \p graphView is the node graph (a digit
    /// there assigns a slot); \p brush is the brush-radius box that [ and ] step.
    ViewerBar(QMainWindow& window, Document& doc, Preview& preview, Viewer& viewer, QWidget& graphView,
              QDoubleSpinBox& brush);
    ~ViewerBar() override;

    QDoubleSpinBox& exposure() { return *exposure_; }
    QDoubleSpinBox& gamma() { return *gamma_; }
    QComboBox& display() { return *display_; }
    QComboBox& view() { return *view_; }
    QComboBox& look() { return *look_; }
    QComboBox& channels() { return *channels_; }
    QComboBox& wipeInput() { return *wipeB_; }
    QAction& wipeAction() { return *wipe_; }
    ComparePreview& compare() { return *compare_; }
    const nodes::ViewerSlots& inputSlots() const { return slots_; }

    /// What digit key \p n does (nodes::slotKeyAction): assign the selected node to slot n
    /// and show it when the node graph has the focus, else show slot n's node.
    void pressSlot(int n);
    /// Shows channels \p c, or RGB if they are shown already (a compositor's R, G, B, Y keys).
    void toggleChannels(DisplayChannels c);
    /// Multiplies the brush radius by \p factor, within the box's range.
    void scaleBrush(double factor);
    /// Re-evaluates the wipe's B input (the graph or the frame changed); nothing if the wipe is off.
    void refreshCompare();
    /// Applies \p s to the controls and the preview. A name the OCIO config lacks is dropped
    /// (the config's default is used) and said in a message; returns that message ("" if none).
    QString applyState(const nodes::ViewerState& s);
    /// The settings the controls show.
    nodes::ViewerState state() const;

signals:
    /// A message for the status bar.
    void message(const QString& text);
    /// The display settings changed: the image should be shown again through them.
    void displayChanged();

private:
    void buildBar(QMainWindow& window);
    void buildMenu(QMainWindow& window);
    void fillViews();
    void fillLooks();
    void fillWipeInputs();
    /// Applies the controls to the preview (and the document); on refusal, says why and
    /// shows the old settings again.
    void applyControls();
    void showControls(const nodes::ViewerState& s);
    void setWipeOn(bool on);

    Document& doc_;
    Preview& preview_;
    Viewer& viewer_;
    QWidget& graphView_;
    QDoubleSpinBox& brush_;
    ComparePreview* compare_;
    nodes::ViewerSlots slots_;
    QDoubleSpinBox* exposure_;
    QDoubleSpinBox* gamma_;
    QComboBox* display_;
    QComboBox* view_;
    QComboBox* look_;
    QComboBox* channels_;
    QComboBox* wipeB_;
    QAction* wipe_;
};

}  // namespace envy::gui
