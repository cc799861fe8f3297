#pragma once
/// \file The viewer: the shown image scaled to fit (display-encoded, pixels kept square and
/// sharp), an error over it when the evaluation failed, and the paper's stroke interaction —
/// with stroke painting on, a drag paints a polyline in image pixel coordinates (left button:
/// the first group, "in"; right button or Shift: the second, "out") and the node's strokes are
/// drawn over the image.
#include <QImage>
#include <QVector>
#include <QWidget>

#include <nlohmann/json.hpp>

#include <array>

namespace envy::gui {

class Viewer : public QWidget {
    Q_OBJECT
public:
    explicit Viewer(QWidget* parent = nullptr);

    void setImage(const QImage& image);
    const QImage& image() const { return image_; }
    /// Text shown over the image ("" clears).
    void setError(const QString& text);
    const QString& error() const { return error_; }

    /// Turns painting on with the two group names a drag fills (e.g. "in", "out"), and the
    /// strokes to draw over the image; setStrokeGroups({}) turns it off.
    void setStrokeGroups(std::array<QString, 2> groups, const nlohmann::json& strokes);
    void clearStrokeGroups();
    bool painting() const { return !groups_[0].isEmpty(); }
    void setBrushRadius(double r) { radius_ = r; }
    double brushRadius() const { return radius_; }

    /// Image pixel coordinates (pixel (x, y) spans [x, x+1]×[y, y+1]) of widget point \p p, and back.
    QPointF toImage(QPointF p) const;
    QPointF toWidget(QPointF imagePoint) const;

    QSize sizeHint() const override { return {512, 512}; }

signals:
    /// A finished drag: the group it was painted into, its points in image pixels, its radius.
    void strokePainted(const QString& group, const QVector<QPointF>& points, double radius);

protected:
    void paintEvent(QPaintEvent*) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;

private:
    /// Where the image is drawn in the widget.
    QRectF imageRect() const;
    void addPoint(QPointF widgetPos);

    QImage image_;
    QString error_;
    std::array<QString, 2> groups_;
    nlohmann::json strokes_;
    double radius_ = 6;
    // The stroke being painted.
    int paintingGroup_ = -1;
    QVector<QPointF> points_;
};

}  // namespace envy::gui
