// The hook through which `envylight-gui --map-view / --layer` (nodes/gui_args.h) reach the
// viewer: they set the map view tool bar (app/gui/map_view_bar.h), as a user would.
#include "app/gui/main_window.h"
#include "app/gui/map_view_bar.h"
#include "core/util/error.h"
#include "nodes/map_view.h"

namespace envy::gui {

QString MainWindow::setViewOptions(const std::string& mapView, const std::string& layer) {
    try {
        // Both parsed before either is applied: a refusal changes nothing.
        const std::optional<MapProjection> p =
            mapView.empty() ? std::nullopt : std::optional(parseMapProjection(mapView, "--map-view"));
        const std::optional<nodes::ImageLayer> l =
            layer.empty() ? std::nullopt : std::optional(nodes::parseImageLayer(layer, "--layer"));
        if (p) {
            mapBar_->setProjection(*p);
            mapBar_->setMapShown(true);
        }
        if (l) mapBar_->setLayer(*l);
    } catch (const Error& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

}  // namespace envy::gui
