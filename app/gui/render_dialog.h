#pragma once
/// \file Render… (File menu, Ctrl+R): renders a frame range of the graph's writers in the
/// background — the same loop as `envylight render GRAPH --frames A-B` (nodes/render_job.h)
/// — with progress and Cancel, while the window stays usable. The job renders a snapshot
/// of the graph taken when Render is pressed, on the preview's evaluator (thread-safe;
/// the scene's transport is computed once for both).
#include <QDialog>

#include <memory>

#include "nodes/progress_monitor.h"
#include "nodes/render_job.h"

class QElapsedTimer;
class QLabel;
class QLineEdit;
class QListWidget;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace envy::gui {

class Document;

class RenderDialog : public QDialog {
    Q_OBJECT
public:
    RenderDialog(Document& doc, nodes::Evaluator& evaluator, QWidget* parent = nullptr);
    /// Cancels a running render and waits for it.
    ~RenderDialog() override;

    /// Takes the frame range and the writers from the document (when shown).
    void refresh();
    /// Starts the render with the dialog's settings; false (and why, in the log) if it cannot.
    bool start();
    void cancel();
    bool running() const { return job_ && !finished_; }

    QSpinBox& firstFrame() { return *first_; }
    QSpinBox& lastFrame() { return *last_; }
    /// One checkable row per writer (sink) node.
    QListWidget& writers() { return *writers_; }
    QLineEdit& outputFolder() { return *outDir_; }
    QPushButton& renderButton() { return *render_; }
    QPushButton& cancelButton() { return *cancel_; }
    /// The log: a line per frame, as the CLI prints them, errors and warnings.
    QString logText() const;
    QString statusText() const;
    int progressPermille() const;

signals:
    /// A render ended (finished, failed or cancelled).
    void renderFinished(const nodes::RenderSummary& summary);

protected:
    void showEvent(QShowEvent* e) override;

private:
    void log(const QString& line);
    void onFrame(const nodes::FrameResult& r);
    void onProgress(int frame, const nodes::ProgressReport& r);
    void onFinished(const nodes::RenderSummary& s, const QString& error);
    void updateButtons();

    Document& doc_;
    nodes::Evaluator& evaluator_;
    QSpinBox* first_;
    QSpinBox* last_;
    QListWidget* writers_;
    QLineEdit* outDir_;
    QPushButton* render_;
    QPushButton* cancel_;
    QProgressBar* bar_;
    QLabel* status_;
    QPlainTextEdit* log_;
    std::unique_ptr<QElapsedTimer> clock_;
    nodes::ProgressMonitor monitor_;
    int framesDone_ = 0, frameCount_ = 0;
    bool finished_ = true;
    std::unique_ptr<nodes::RenderJob> job_;  // last: stops before the rest goes
};

}  // namespace envy::gui
