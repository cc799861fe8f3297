#pragma once
/// \file The map view pane: an EnvMap or Layers output drawn as nodes::MapView computed it
/// (lat-long or the two hemispheres), with its overlay raster, its marks (ω_c, ω_r → ω_t,
/// the pivot) and the light directions of the render pixel under the cursor, scaled to fit.
/// Only drawing lives here: every position comes from nodes/map_view.h.
#include <QImage>
#include <QWidget>

#include <memory>
#include <vector>

#include "nodes/map_view.h"

namespace envy::gui {

class MapViewWidget : public QWidget {
    Q_OBJECT
public:
    explicit MapViewWidget(QWidget* parent = nullptr);

    /// Shows \p image (display-encoded, the size of view's layout) with \p view's overlays.
    void setView(const QImage& image, std::shared_ptr<const nodes::MapView> view);
    const QImage& image() const { return image_; }
    const std::shared_ptr<const nodes::MapView>& view() const { return view_; }
    /// Text over the pane ("" clears).
    void setError(const QString& text);
    const QString& error() const { return error_; }
    /// Light directions to mark, each with its share of the hovered pixel (empty clears).
    void setHighlight(std::vector<std::pair<Vec3, float>> directions);
    const std::vector<std::pair<Vec3, float>>& highlight() const { return highlight_; }

    /// Map image points of widget point \p p, and back.
    QPointF toImage(QPointF p) const;
    QPointF toWidget(QPointF imagePoint) const;

    QSize sizeHint() const override { return {512, 256}; }

signals:
    /// The cursor is over map image point \p p (or left the pane: hoverLeft()).
    void hovered(QPointF p);
    void hoverLeft();

protected:
    void paintEvent(QPaintEvent*) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void leaveEvent(QEvent*) override;

private:
    QRectF imageRect() const;

    QImage image_, overlay_;
    std::shared_ptr<const nodes::MapView> view_;
    QString error_;
    std::vector<std::pair<Vec3, float>> highlight_;
};

}  // namespace envy::gui
