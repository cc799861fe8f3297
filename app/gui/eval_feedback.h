#pragma once
/// \file How the window tells the user about the viewer's evaluation (docs/gui.md,
/// "Progress and messages"): a request not answered within kBusyAfterMs shows the progress
/// bar (step, percent, time left, Cancel) and marks the viewer's image stale — the image
/// stays, an error or "Nothing to view" text of the previous graph goes — until its result
/// is shown; each result fills the Messages panel and the nodes' warning badges.
#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

#include <string>

#include "app/gui/preview.h"
#include "nodes/progress_monitor.h"

namespace envy::gui {

class GraphScene;
class MessagesPanel;
class ProgressBar;
class StaleBadge;
class Viewer;

class EvalFeedback : public QObject {
    Q_OBJECT
public:
    /// Evaluations quicker than this show no progress (no flicker while dragging a slider).
    static constexpr int kBusyAfterMs = 250;

    EvalFeedback(Preview& preview, Viewer& viewer, GraphScene& scene, QWidget* window);

    ProgressBar* progressBar() const { return bar_; }
    MessagesPanel* messages() const { return messages_; }
    StaleBadge* staleBadge() const { return badge_; }

    /// The window asked for (revision, node, frame).
    void requested(uint64_t revision, const std::string& node, int frame);
    /// Nothing is asked (no node to view).
    void idle();
    /// The window shows \p u.
    void shown(const PreviewUpdate& u);
    /// Whether a request is waiting for its result.
    bool waiting() const { return waiting_; }
    /// Stops the running evaluation (the Cancel button).
    void cancel();

signals:
    /// Evaluate button after a cancel.
    void resumeRequested();

private:
    void becomeBusy();
    void onProgress(uint64_t revision, const nodes::ProgressReport& r);
    void onPartial(uint64_t revision, const QImage& image);
    /// The badge's text for the running evaluation.
    QString badgeText(const QString& what) const;
    double now() const { return clock_.elapsed() / 1000.0; }

    Preview& preview_;
    Viewer& viewer_;
    GraphScene& scene_;
    ProgressBar* bar_;
    StaleBadge* badge_;
    MessagesPanel* messages_;
    QTimer busyTimer_;
    QElapsedTimer clock_;
    nodes::ProgressMonitor monitor_;
    bool waiting_ = false, busy_ = false;
    bool partialShown_ = false;  ///< the viewer shows the precompute's partial image
    uint64_t revision_ = 0;
    std::string node_;
    int frame_ = 0;
};

}  // namespace envy::gui
