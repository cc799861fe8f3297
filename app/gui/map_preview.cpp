#include "app/gui/map_preview.h"

#include <cstring>

namespace envy::gui {

using namespace envy::nodes;

MapPreview::MapPreview(Preview& preview, QObject* parent) : QObject(parent), preview_(preview) {
    session_ = std::make_unique<PreviewSession>(preview_.evaluator(), [this](const PreviewResult& r) { onResult(r); });
}

MapPreview::~MapPreview() { session_.reset(); }

void MapPreview::request(std::shared_ptr<const GraphData> graph, const std::string& node, const std::string& output,
                         const std::string& deltaNode, int frame, const MapViewSettings& settings) {
    uint64_t seq;
    {
        std::lock_guard lock(mu_);
        seq = ++sequence_;
        latest_ = {seq, graph, deltaNode, frame, settings};
    }
    session_->request({std::move(graph), seq, node, output, frame});
}

void MapPreview::cancel() { session_->cancel(); }

void MapPreview::onResult(const PreviewResult& r) {
    Pending p;
    {
        std::lock_guard lock(mu_);
        if (r.revision != latest_.sequence) return;  // a newer request is on its way
        p = latest_;
    }
    MapPreviewUpdate u;
    u.sequence = r.revision;
    u.node = QString::fromStdString(r.node);
    if (!r.error.empty()) {
        u.error = QString::fromStdString(r.error);
    } else {
        try {
            MapViewInputs in{r.value, p.settings.layer, nullptr};
            if (!p.deltaNode.empty())  // computed with the Select's layers: a cache hit
                if (auto d = valueAs<EnvMapValue>(preview_.evaluator().evaluate(*p.graph, p.deltaNode, "delta", p.frame)))
                    in.delta = d->mapPtr();
            auto view = std::make_shared<const MapView>(makeMapView(in, {p.settings.projection, p.settings.size}, p.settings.overlays));
            auto display = preview_.currentDisplay();
            if (!display) throw Error("display transform", "no OCIO config: maps cannot be displayed");
            u.image = toDisplayImage(view->image, *display);
            u.view = std::move(view);
        } catch (const std::exception& e) {
            u.error = QString("node '%1': %2").arg(u.node, QString::fromStdString(e.what()));
        }
    }
    QMetaObject::invokeMethod(
        this,
        [this, u] {
            if (u.sequence < shown_) return;
            shown_ = u.sequence;
            emit updated(u);
        },
        Qt::QueuedConnection);
}

}  // namespace envy::gui
