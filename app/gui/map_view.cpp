#include "app/gui/map_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace envy::gui {

namespace {

QColor markerColor(nodes::MapMarker::Kind k) {
    using K = nodes::MapMarker::Kind;
    switch (k) {
        case K::Brightest: return QColor(255, 255, 255);
        case K::Reference: return QColor(90, 200, 255);
        case K::Target: return QColor(255, 120, 230);
        case K::Applied: return QColor(255, 170, 60);
        case K::Pivot: return QColor(170, 255, 120);
    }
    return Qt::white;
}

}  // namespace

MapViewWidget::MapViewWidget(QWidget* parent) : QWidget(parent) {
    setMinimumSize(96, 64);  // small windows (a 640×480 screenshot) still fit
    setMouseTracking(true);
}

void MapViewWidget::setView(const QImage& image, std::shared_ptr<const nodes::MapView> view) {
    image_ = image;
    view_ = std::move(view);
    overlay_ = QImage();
    if (view_ && !view_->overlay.empty()) {
        const int w = view_->layout.width(), h = view_->layout.height();
        overlay_ = QImage(w, h, QImage::Format_RGBA8888);
        for (int y = 0; y < h; ++y) std::memcpy(overlay_.scanLine(y), view_->overlay.data() + size_t(y) * size_t(w) * 4, size_t(w) * 4);
    }
    update();
}

void MapViewWidget::setError(const QString& text) {
    if (text == error_) return;
    error_ = text;
    update();
}

void MapViewWidget::setHighlight(std::vector<std::pair<Vec3, float>> directions) {
    highlight_ = std::move(directions);
    update();
}

QRectF MapViewWidget::imageRect() const {
    if (image_.isNull()) return {};
    const double s = std::min(width() / double(image_.width()), height() / double(image_.height()));
    const double w = image_.width() * s, h = image_.height() * s;
    return {(width() - w) / 2, (height() - h) / 2, w, h};
}

QPointF MapViewWidget::toImage(QPointF p) const {
    const QRectF r = imageRect();
    if (r.isEmpty()) return {};
    return (p - r.topLeft()) / (r.width() / image_.width());
}

QPointF MapViewWidget::toWidget(QPointF q) const {
    const QRectF r = imageRect();
    if (r.isEmpty()) return {};
    return r.topLeft() + q * (r.width() / image_.width());
}

void MapViewWidget::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), QColor(24, 24, 24));
    const QRectF r = imageRect();
    if (!image_.isNull()) p.drawImage(r, image_);
    if (!overlay_.isNull()) p.drawImage(r, overlay_);
    p.setRenderHint(QPainter::Antialiasing);
    auto at = [&](const Vec2& v) { return toWidget(QPointF(v.x, v.y)); };
    if (view_) {
        for (const auto& arrow : view_->arrows) {
            if (arrow.size() < 2) continue;
            QPainterPath path(at(arrow[0]));
            for (size_t i = 1; i < arrow.size(); ++i) path.lineTo(at(arrow[i]));
            p.setPen(QPen(QColor(255, 200, 80), 2));
            p.drawPath(path);
        }
        // The head on the piece that ends at ω_t.
        if (!view_->arrows.empty() && view_->arrows.back().size() >= 2) {
            const auto& a = view_->arrows.back();
            const QPointF tip = at(a.back()), back = at(a[a.size() - 2]);
            QLineF dir(tip, back);
            if (dir.length() > 0) {
                dir.setLength(10);
                QLineF l1 = dir, l2 = dir;
                l1.setAngle(dir.angle() + 25);
                l2.setAngle(dir.angle() - 25);
                p.drawLine(l1);
                p.drawLine(l2);
            }
        }
        for (const nodes::MapMarker& m : view_->markers) {
            const QPointF c = at(m.position);
            p.setPen(QPen(Qt::black, 3));
            p.drawEllipse(c, 6, 6);
            p.setPen(QPen(markerColor(m.kind), 2));
            p.drawEllipse(c, 6, 6);
            const QString label = QString::fromStdString(m.label);
            p.setPen(Qt::black);  // a shadow, so the label reads on a bright sky too
            p.drawText(c + QPointF(9, -7), label);
            p.setPen(markerColor(m.kind));
            p.drawText(c + QPointF(8, -8), label);
        }
        // The texels lighting the hovered render pixel: circles growing with their share.
        for (const auto& [dir, share] : highlight_) {
            if (auto pos = view_->layout.position(dir)) {
                const double radius = 3 + 14 * std::sqrt(std::clamp(double(share), 0.0, 1.0));
                p.setPen(QPen(QColor(0, 255, 255), 1.5));
                p.drawEllipse(at(*pos), radius, radius);
            }
        }
    }
    if (!error_.isEmpty()) {
        p.fillRect(rect(), QColor(0, 0, 0, 150));
        p.setPen(QColor(255, 110, 110));
        p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap, error_);
    }
}

void MapViewWidget::mouseMoveEvent(QMouseEvent* e) {
    if (!image_.isNull()) emit hovered(toImage(e->localPos()));
    QWidget::mouseMoveEvent(e);
}

void MapViewWidget::leaveEvent(QEvent*) { emit hoverLeft(); }

}  // namespace envy::gui
