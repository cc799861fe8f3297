#include "app/gui/compare_preview.h"

#include "nodes/value.h"

namespace envy::gui {

using namespace envy::nodes;

ComparePreview::ComparePreview(Preview& main, QObject* parent) : QObject(parent), main_(main) {
    session_ = std::make_unique<PreviewSession>(main_.evaluator(), [this](const PreviewResult& r) { onResult(r); });
}

ComparePreview::~ComparePreview() { session_.reset(); }

void ComparePreview::request(const Graph& graph, const std::string& node, const std::string& output, int frame) {
    {
        std::lock_guard lock(mutex_);
        settings_ = main_.displaySettings();
    }
    session_->request({graph.snapshot(), graph.revision(), node, output, frame});
}

void ComparePreview::cancel() { session_->cancel(); }

void ComparePreview::onResult(const PreviewResult& r) {
    PreviewUpdate u;
    u.revision = r.revision;
    u.frame = r.frame;
    u.node = QString::fromStdString(r.node);
    u.milliseconds = r.milliseconds;
    DisplaySettings settings;
    {
        std::lock_guard lock(mutex_);
        settings = settings_;
    }
    if (!r.error.empty()) {
        u.error = QString::fromStdString(r.error);
        u.errorNode = QString::fromStdString(r.errorNode);
    } else if (auto img = valueAs<ImageValue>(r.value); !img) {
        u.error = QString("node '%1': output '%2' is not an image").arg(u.node, QString::fromStdString(r.output));
    } else {
        try {
            u.image = toDisplayImage(img->image(), DisplayTransform(settings));  // configs are cached
        } catch (const std::exception& e) {
            u.error = QString::fromStdString(std::string("display transform: ") + e.what());
        }
    }
    QMetaObject::invokeMethod(
        this,
        [this, u] {
            if (u.revision < shownRevision_) return;
            shownRevision_ = u.revision;
            emit updated(u);
        },
        Qt::QueuedConnection);
}

}  // namespace envy::gui
