#pragma once
/// \file The map view's evaluation: a second nodes::PreviewSession on the viewer's Evaluator
/// (so both panes share one cache and one transport), turning an EnvMap or Layers output
/// into a nodes::MapView and a display-encoded QImage on the worker thread.
#include <QImage>
#include <QObject>
#include <QString>

#include <memory>
#include <mutex>
#include <string>

#include "app/gui/preview.h"
#include "nodes/map_view.h"

namespace envy::gui {

/// What the map view draws and how.
struct MapViewSettings {
    MapProjection projection = MapProjection::LatLong;
    nodes::ImageLayer layer = nodes::ImageLayer::Sum;
    nodes::MapOverlayToggles overlays;
    int size = 256;  ///< the projection's height in pixels
};

/// One result, on the GUI thread.
struct MapPreviewUpdate {
    uint64_t sequence = 0;  ///< of the request it answers
    QString node;
    QImage image;  ///< display-encoded map, null on failure
    std::shared_ptr<const nodes::MapView> view;  ///< overlays, marks, readouts; null on failure
    QString error;
};

class MapPreview : public QObject {
    Q_OBJECT
public:
    /// Evaluates on \p preview's Evaluator and shows through its display transform.
    explicit MapPreview(Preview& preview, QObject* parent = nullptr);
    ~MapPreview() override;

    /// Draws output \p output of \p node of \p graph at \p frame as \p settings say, with Δ
    /// from \p deltaNode's "delta" output ("" for none).
    void request(std::shared_ptr<const nodes::GraphData> graph, const std::string& node, const std::string& output,
                 const std::string& deltaNode, int frame, const MapViewSettings& settings);
    void cancel();
    bool busy() const { return session_->busy(); }

signals:
    void updated(const envy::gui::MapPreviewUpdate& update);

private:
    struct Pending {
        uint64_t sequence = 0;
        std::shared_ptr<const nodes::GraphData> graph;
        std::string deltaNode;
        int frame = 1;
        MapViewSettings settings;
    };
    void onResult(const nodes::PreviewResult& r);  // worker thread

    Preview& preview_;
    std::mutex mu_;
    Pending latest_;  // what the newest request asked for
    uint64_t sequence_ = 0;
    uint64_t shown_ = 0;
    std::unique_ptr<nodes::PreviewSession> session_;  // last: stops before the rest goes
};

}  // namespace envy::gui
