#pragma once
/// \file The wipe's second image (B): a PreviewSession of its own on the main Preview's
/// Evaluator — so A and B share one transport cache and one set of cached node results — with
/// results shown through the main Preview's display settings.
#include <QObject>

#include <memory>

#include "app/gui/preview.h"

namespace envy::gui {

class ComparePreview : public QObject {
    Q_OBJECT
public:
    /// \p main outlives this object.
    explicit ComparePreview(Preview& main, QObject* parent = nullptr);
    ~ComparePreview() override;

    /// Evaluates output \p output of \p node, shown through \p main's current display settings.
    void request(const nodes::Graph& graph, const std::string& node, const std::string& output, int frame);
    void cancel();
    bool busy() const { return session_->busy(); }

signals:
    void updated(const envy::gui::PreviewUpdate& update);

private:
    void onResult(const nodes::PreviewResult& r);  // worker thread

    Preview& main_;
    std::mutex mutex_;
    DisplaySettings settings_;  ///< those of the newest request (read on the worker)
    uint64_t shownRevision_ = 0;
    std::unique_ptr<nodes::PreviewSession> session_;  // last: stops before the rest goes
};

}  // namespace envy::gui
