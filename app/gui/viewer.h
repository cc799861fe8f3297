#pragma once
/// \file The viewer: the shown image (display-encoded, pixels kept square and sharp) placed by
/// a zoom and pan (nodes/viewer_transform.h: the wheel zooms about the cursor, a middle drag
/// pans, fit and 1:1), an error over it when the evaluation failed, the A/B wipe (A left of a
/// draggable line, B right), and the paper's stroke interaction: with stroke painting on, a
/// drag paints a polyline in image pixel coordinates (left button: the first group, "in" or
/// "reference"; right button or Shift: the second, "out" or "target"), Ctrl+click asks to
/// erase the stroke under the cursor, a circle shows the brush, and the node's strokes are
/// drawn over the image through the same transform.
#include <QImage>
#include <QVector>
#include <QWidget>

#include <nlohmann/json.hpp>

#include <array>

#include "nodes/viewer_compare.h"
#include "nodes/viewer_transform.h"

namespace envy::gui {

class Viewer : public QWidget {
    Q_OBJECT
public:
    explicit Viewer(QWidget* parent = nullptr);

    /// Shows \p image; the zoom and pan stay unless the view is fitted (it is until the user
    /// zooms or pans) or the image size changed while fitted.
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
    void setBrushRadius(double r);
    double brushRadius() const { return radius_; }

    /// Image pixel coordinates (pixel (x, y) spans [x, x+1]×[y, y+1]) of widget point \p p, and back.
    QPointF toImage(QPointF p) const;
    QPointF toWidget(QPointF imagePoint) const;

    /// Zoom and pan.
    const nodes::ViewTransform& transform() const { return transform_; }
    void setTransform(const nodes::ViewTransform& t);
    /// Fits the image to the widget (F) and keeps it fitted through resizes.
    void fit();
    /// One image pixel per screen pixel (numpad 1), centred.
    void oneToOne();
    bool fitted() const { return fitted_; }
    /// Zooms by \p factor keeping the image point under widget point \p anchor in place.
    void zoomAbout(QPointF anchor, double factor);

    /// The wipe: B's image drawn right of the line, this viewer's image (A) left of it.
    void setWipe(const nodes::Wipe& wipe);
    const nodes::Wipe& wipe() const { return wipe_; }
    void setCompareImage(const QImage& b);
    const QImage& compareImage() const { return compare_; }

    QSize sizeHint() const override { return {512, 512}; }

signals:
    /// A finished drag: the group it was painted into, its points in image pixels, its radius.
    void strokePainted(const QString& group, const QVector<QPointF>& points, double radius);
    /// Ctrl+click at image point \p at: erase the stroke there; \p tolerance is in image
    /// pixels (a few screen pixels at the current zoom).
    void strokeEraseRequested(QPointF at, double tolerance);
    /// The user dragged the wipe line to \p position (a fraction of the image width).
    void wipeMoved(double position);

protected:
    void paintEvent(QPaintEvent*) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    void resizeEvent(QResizeEvent* e) override;
    void leaveEvent(QEvent* e) override;

private:
    /// Where the image is drawn in the widget.
    QRectF imageRect() const;
    void addPoint(QPointF widgetPos);
    void drawStrokes(class QPainter& p) const;
    void drawWipe(class QPainter& p) const;
    bool wipeActive() const { return wipe_.on && !compare_.isNull() && !image_.isNull(); }
    double wipeLineWidgetX() const;

    QImage image_, compare_;
    QString error_;
    std::array<QString, 2> groups_;
    nlohmann::json strokes_;
    double radius_ = 6;
    nodes::ViewTransform transform_;
    bool fitted_ = true;
    nodes::Wipe wipe_;
    // The gesture in progress.
    enum class Drag { None, Paint, Pan, Wipe } drag_ = Drag::None;
    int paintingGroup_ = -1;
    QVector<QPointF> points_;
    QPointF lastPos_;
    QPointF cursor_{-1, -1};  ///< the mouse, for the brush circle (negative: outside)
};

}  // namespace envy::gui
