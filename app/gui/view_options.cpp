// The hook through which `envylight-gui --map-view / --layer` (nodes/gui_args.h) reach the
// viewer. The map views and layer previews are the map-view work of issue 10: until they
// land the hook refuses what it cannot show, so a screenshot asked for one fails (exit 2)
// instead of silently showing something else.
#include "app/gui/main_window.h"

namespace envy::gui {

QString MainWindow::setViewOptions(const std::string& mapView, const std::string& layer) {
    if (!mapView.empty()) return QString("--map-view %1: map views are not in this build yet").arg(QString::fromStdString(mapView));
    if (!layer.empty()) return QString("--layer %1: layer previews are not in this build yet").arg(QString::fromStdString(layer));
    return {};
}

}  // namespace envy::gui
