#pragma once
/// \file The viewer's evaluation: one Evaluator and one PreviewSession, with results turned
/// into display-encoded QImages (through OCIO) on the worker thread and handed to the GUI
/// thread by a queued call, so the GUI thread neither evaluates nor colour-converts.
#include <QImage>
#include <QObject>
#include <QString>

#include <memory>
#include <optional>
#include <string>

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
    QString error;      ///< "" on success
    QString errorNode;  ///< the node that failed ("" when unknown or on success)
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
    /// Drops what is pending or running.
    void cancel();
    bool busy() const { return session_->busy(); }
    nodes::Evaluator& evaluator() { return evaluator_; }

signals:
    /// A result not older than the one shown before it.
    void updated(const envy::gui::PreviewUpdate& update);

private:
    void onResult(const nodes::PreviewResult& r);  // worker thread
    void deliver(const PreviewUpdate& u);          // GUI thread

    nodes::Evaluator evaluator_;
    std::optional<DisplayTransform> display_;
    QString displayError_;  ///< why there is no display transform (no OCIO config)
    uint64_t shownRevision_ = 0;
    std::unique_ptr<nodes::PreviewSession> session_;  // last: stops before the rest goes
};

/// \p image as a display-encoded QImage through \p display (RGB888).
QImage toDisplayImage(const ImageRgb& image, const DisplayTransform& display);

}  // namespace envy::gui
