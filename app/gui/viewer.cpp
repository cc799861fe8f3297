#include "app/gui/viewer.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace envy::gui {

namespace {

const QColor kGroupColor[2] = {QColor(60, 230, 90, 150), QColor(240, 60, 60, 150)};

}  // namespace

Viewer::Viewer(QWidget* parent) : QWidget(parent) {
    setMinimumSize(160, 160);
    setAutoFillBackground(false);
    setMouseTracking(false);
}

void Viewer::setImage(const QImage& image) {
    image_ = image;
    update();
}

void Viewer::setError(const QString& text) {
    if (text == error_) return;
    error_ = text;
    update();
}

void Viewer::setStrokeGroups(std::array<QString, 2> groups, const nlohmann::json& strokes) {
    groups_ = std::move(groups);
    strokes_ = strokes;
    update();
}

void Viewer::clearStrokeGroups() {
    groups_ = {};
    strokes_ = nullptr;
    paintingGroup_ = -1;
    points_.clear();
    update();
}

QRectF Viewer::imageRect() const {
    if (image_.isNull()) return {};
    const double s = std::min(width() / double(image_.width()), height() / double(image_.height()));
    const double w = image_.width() * s, h = image_.height() * s;
    return {(width() - w) / 2, (height() - h) / 2, w, h};
}

QPointF Viewer::toImage(QPointF p) const {
    const QRectF r = imageRect();
    if (r.isEmpty()) return {};
    const double s = r.width() / image_.width();
    return (p - r.topLeft()) / s;
}

QPointF Viewer::toWidget(QPointF q) const {
    const QRectF r = imageRect();
    if (r.isEmpty()) return {};
    return r.topLeft() + q * (r.width() / image_.width());
}

void Viewer::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), QColor(30, 30, 30));
    const QRectF r = imageRect();
    if (!image_.isNull()) p.drawImage(r, image_);  // no smoothing: one pixel stays one square
    const double scale = r.isEmpty() ? 1.0 : r.width() / image_.width();
    p.setRenderHint(QPainter::Antialiasing);
    auto drawStroke = [&](const QVector<QPointF>& pts, double radius, const QColor& c) {
        if (pts.isEmpty()) return;
        QPen pen(c, std::max(1.0, 2 * radius * scale), Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin);
        p.setPen(pen);
        if (pts.size() == 1) {
            p.drawPoint(toWidget(pts[0]));
            return;
        }
        QPainterPath path(toWidget(pts[0]));
        for (int i = 1; i < pts.size(); ++i) path.lineTo(toWidget(pts[i]));
        p.drawPath(path);
    };
    if (painting() && strokes_.is_object() && !r.isEmpty()) {
        for (int g = 0; g < 2; ++g) {
            const std::string name = groups_[size_t(g)].toStdString();
            if (!strokes_.contains(name) || !strokes_[name].is_array()) continue;
            for (const auto& s : strokes_[name]) {
                QVector<QPointF> pts;
                if (s.contains("points"))
                    for (const auto& pt : s["points"])
                        if (pt.is_array() && pt.size() == 2) pts << QPointF(pt[0].get<double>(), pt[1].get<double>());
                drawStroke(pts, s.value("radius", 6.0), kGroupColor[g]);
            }
        }
    }
    if (paintingGroup_ >= 0) drawStroke(points_, radius_, kGroupColor[paintingGroup_].lighter(130));
    if (!error_.isEmpty()) {
        p.fillRect(rect(), QColor(0, 0, 0, 150));
        p.setPen(QColor(255, 110, 110));
        p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap, error_);
    }
}

void Viewer::addPoint(QPointF widgetPos) {
    // Clamped into the image (a point outside it is an error for the Select node), and
    // rounded to 1/100 pixel so files stay readable.
    QPointF q = toImage(widgetPos);
    const double eps = 1e-3;
    q.setX(std::round(std::clamp(q.x(), 0.0, image_.width() - eps) * 100) / 100);
    q.setY(std::round(std::clamp(q.y(), 0.0, image_.height() - eps) * 100) / 100);
    if (!points_.isEmpty() && QLineF(points_.back(), q).length() < 0.5) return;  // half a pixel apart at least
    points_ << q;
    update();
}

void Viewer::mousePressEvent(QMouseEvent* e) {
    if (!painting() || image_.isNull() || !imageRect().contains(e->localPos())) return QWidget::mousePressEvent(e);
    const bool second = e->button() == Qt::RightButton || (e->modifiers() & Qt::ShiftModifier);
    if (e->button() != Qt::LeftButton && e->button() != Qt::RightButton) return QWidget::mousePressEvent(e);
    paintingGroup_ = second ? 1 : 0;
    points_.clear();
    addPoint(e->localPos());
    e->accept();
}

void Viewer::mouseMoveEvent(QMouseEvent* e) {
    if (paintingGroup_ < 0) return QWidget::mouseMoveEvent(e);
    addPoint(e->localPos());
}

void Viewer::mouseReleaseEvent(QMouseEvent* e) {
    if (paintingGroup_ < 0) return QWidget::mouseReleaseEvent(e);
    addPoint(e->localPos());
    const QString group = groups_[size_t(paintingGroup_)];
    const QVector<QPointF> pts = points_;
    paintingGroup_ = -1;
    points_.clear();
    update();
    emit strokePainted(group, pts, radius_);
}

}  // namespace envy::gui
