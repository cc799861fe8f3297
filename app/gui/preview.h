#pragma once
/// \file The viewer's evaluation: one Evaluator and one PreviewSession, with results turned
/// into display-encoded QImages (through OCIO) on the worker thread and handed to the GUI
/// thread by a queued call, so the GUI thread neither evaluates nor colour-converts.
#include <QImage>
#include <QObject>
#include <QPair>
#include <QString>
#include <QVector>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/image/ocio_display.h"
#include "nodes/evaluator.h"
#include "nodes/graph.h"
#include "nodes/preview_session.h"

namespace envy::gui {

/// One result, on the GUI thread.
struct PreviewUpdate {
    uint64_t revision = 0;
    int frame = 1;
    QString node;
    QImage image;       ///< display-encoded; null on failure
    nodes::ValuePtr value;  ///< the evaluated Image (linear pixels, for readouts); null on failure
    QString error;      ///< "" on success
    QString errorNode;  ///< the node that failed ("" when unknown or on success)
    /// (node id, message) of the warnings of the nodes the image depends on.
    QVector<QPair<QString, QString>> warnings;
    double milliseconds = 0;
};

class Preview : public QObject {
    Q_OBJECT
public:
    explicit Preview(QObject* parent = nullptr);
    /// Cancels what runs and joins the worker before the object goes.
    ~Preview() override;

    /// Evaluates output \p output of \p node of \p graph's current content at \p frame.
    void request(const nodes::Graph& graph, const std::string& node, const std::string& output, int frame);
    /// The same for a snapshot made elsewhere (a nodes::ViewPlan's) tagged with \p revision.
    void request(std::shared_ptr<const nodes::GraphData> graph, uint64_t revision, const std::string& node,
                 const std::string& output, int frame);
    /// Drops what is pending or running.
    void cancel();
    bool busy() const { return session_->busy(); }
    nodes::Evaluator& evaluator() { return evaluator_; }

    /// Shows images through \p settings from now on (the next result; request again to
    /// re-show the current one, which the evaluator then finds cached). Returns "" or, if the
    /// settings are refused (unknown display or view, no config), why; the old ones stay.
    QString setDisplay(const DisplaySettings& settings);
    const DisplaySettings& displaySettings() const { return settings_; }
    /// The current config's displays and the views of \p display (empty without a config).
    std::vector<std::string> displays() const;
    std::vector<std::string> views(const std::string& display) const;
    /// The display transform in use (null without a config); thread-safe.
    std::shared_ptr<const DisplayTransform> currentDisplay() const;
    /// The resolved display and view names ("" without a config).
    std::string display() const;
    std::string view() const;

signals:
    /// A result not older than the one shown before it.
    void updated(const envy::gui::PreviewUpdate& update);
    /// A progress report of the running evaluation (of the request of Graph revision
    /// \p revision), on the GUI thread.
    void progressed(uint64_t revision, const envy::nodes::ProgressReport& report);
    /// The running evaluation's partial image (the precompute's so far), display-encoded.
    void partial(uint64_t revision, const QImage& image);

private:
    void onResult(const nodes::PreviewResult& r);  // worker thread
    void onProgress(uint64_t revision, const nodes::ProgressReport& r);  // worker thread
    void onPartial(uint64_t revision, const ImageRgb& image);             // worker thread
    void deliver(const PreviewUpdate& u);          // GUI thread

    nodes::Evaluator evaluator_;
    mutable std::mutex displayMutex_;  // display_ is read on the worker, replaced on the GUI thread
    std::shared_ptr<const DisplayTransform> display_;
    DisplaySettings settings_;
    QString displayError_;  ///< why there is no display transform (no OCIO config)
    uint64_t shownRevision_ = 0;
    std::unique_ptr<nodes::PreviewSession> session_;  // last: stops before the rest goes
};

/// \p image as a display-encoded QImage through \p display (RGB888).
QImage toDisplayImage(const ImageRgb& image, const DisplayTransform& display);

}  // namespace envy::gui
