#pragma once
/// \file The map view's tool bar: projection (lat-long or hemispheres, H toggles), the
/// overlays (mask outline, Δ, ω_c, ω_r → ω_t), the layer shown on the map and on the render
/// (Lf + Lb, Lf, Lb: Shift+S, Shift+F, Shift+B; L cycles) and the map pane itself (M).
#include <QToolBar>

#include "app/gui/map_preview.h"

class QAction;
class QComboBox;

namespace envy::gui {

class MapViewBar : public QToolBar {
    Q_OBJECT
public:
    /// The keys act in \p parent's window (the main window).
    explicit MapViewBar(QWidget* parent = nullptr);

    MapViewSettings settings() const;
    bool mapShown() const;
    void setProjection(MapProjection p);
    void setLayer(nodes::ImageLayer layer);
    void setMapShown(bool on);

    QComboBox& projectionBox() { return *projection_; }
    QComboBox& layerBox() { return *layer_; }
    QAction& outlineAction() { return *outline_; }
    QAction& deltaAction() { return *delta_; }
    QAction& brightestAction() { return *brightest_; }
    QAction& translationAction() { return *translation_; }
    QAction& mapAction() { return *map_; }

signals:
    /// Any control changed.
    void changed();

private:
    QComboBox* projection_;
    QComboBox* layer_;
    QAction* outline_;
    QAction* delta_;
    QAction* brightest_;
    QAction* translation_;
    QAction* map_;
};

}  // namespace envy::gui
