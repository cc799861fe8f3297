#include "app/gui/viewer.h"

#include <QFontMetricsF>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace envy::gui {

namespace {

const QColor kGroupColor[2] = {QColor(60, 230, 90, 150), QColor(240, 60, 60, 150)};

glm::dvec2 vec(QPointF p) { return {p.x(), p.y()}; }
QPointF point(glm::dvec2 v) { return {v.x, v.y}; }
glm::dvec2 sizeOf(const QImage& i) { return {double(i.width()), double(i.height())}; }

}  // namespace

Viewer::Viewer(QWidget* parent) : QWidget(parent) {
    setMinimumSize(160, 160);
    setAutoFillBackground(false);
    setMouseTracking(true);  // the brush circle follows the cursor
    setFocusPolicy(Qt::StrongFocus);
}

void Viewer::setImage(const QImage& image) {
    const bool resized = image.size() != image_.size();
    image_ = image;
    if (fitted_ || (resized && !image.isNull())) fit();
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
    if (drag_ == Drag::Paint) drag_ = Drag::None;
    points_.clear();
    update();
}

void Viewer::setBrushRadius(double r) {
    radius_ = r;
    update();
}

void Viewer::setTransform(const nodes::ViewTransform& t) {
    transform_ = t;
    fitted_ = false;
    update();
}

void Viewer::fit() {
    transform_ = nodes::ViewTransform::fit(sizeOf(image_), {double(width()), double(height())});
    fitted_ = true;
    update();
}

void Viewer::oneToOne() {
    setTransform(nodes::ViewTransform::oneToOne(sizeOf(image_), {double(width()), double(height())}));
}

void Viewer::zoomAbout(QPointF anchor, double factor) { setTransform(transform_.zoomedAbout(vec(anchor), factor)); }

void Viewer::setWipe(const nodes::Wipe& wipe) {
    wipe_ = wipe;
    update();
}

void Viewer::setCompareImage(const QImage& b) {
    compare_ = b;
    update();
}

QRectF Viewer::imageRect() const {
    if (image_.isNull()) return {};
    return {toWidget({0, 0}), toWidget(QPointF(image_.width(), image_.height()))};
}

QPointF Viewer::toImage(QPointF p) const { return point(transform_.toImage(vec(p))); }
QPointF Viewer::toWidget(QPointF q) const { return point(transform_.toWidget(vec(q))); }

double Viewer::wipeLineWidgetX() const { return toWidget({wipe_.lineX(image_.width()), 0}).x(); }

void Viewer::resizeEvent(QResizeEvent*) {
    if (fitted_) fit();
}

void Viewer::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), QColor(30, 30, 30));
    const QRectF r = imageRect();
    if (!image_.isNull()) {
        // No smoothing: one pixel stays one square at every zoom.
        if (wipeActive()) {
            const double x = wipeLineWidgetX();
            p.save();
            p.setClipRect(QRectF(QPointF(-1e6, -1e6), QPointF(x, 1e6)));
            p.drawImage(r, image_);
            p.setClipRect(QRectF(QPointF(x, -1e6), QPointF(1e6, 1e6)));
            p.drawImage(QRectF(toWidget({0, 0}), toWidget(QPointF(compare_.width(), compare_.height()))), compare_);
            p.restore();
        } else {
            p.drawImage(r, image_);
        }
    }
    p.setRenderHint(QPainter::Antialiasing);
    drawStrokes(p);
    if (wipeActive()) drawWipe(p);
    if (painting() && !image_.isNull() && cursor_.x() >= 0 && drag_ != Drag::Pan) {
        // The brush: a circle of the radius the next stroke gets, at the zoom shown.
        const double rr = std::max(1.0, radius_ * transform_.scale());
        p.setBrush(Qt::NoBrush);
        p.setPen(QPen(QColor(0, 0, 0, 160), 3));
        p.drawEllipse(cursor_, rr, rr);
        p.setPen(QPen(QColor(255, 255, 255, 220), 1));
        p.drawEllipse(cursor_, rr, rr);
    }
    if (!image_.isNull()) {
        // The zoom, as a compositor's viewer shows it (100% is one image pixel per screen pixel).
        const QString zoom = QString("%1%2").arg(std::round(transform_.scale() * 1000) / 10).arg(fitted_ ? "% (fit)" : "%");
        const QRectF box(4, height() - 24, QFontMetricsF(p.font()).horizontalAdvance(zoom) + 12, 20);
        // Only beside the image, never over it: what the viewer shows of the image is the image.
        if (!box.intersects(imageRect())) {
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(0, 0, 0, 150));
        p.drawRoundedRect(box, 3, 3);
        p.setPen(QColor(220, 220, 220));
        p.drawText(box, Qt::AlignCenter, zoom);
        }
    }
    if (!error_.isEmpty()) {
        p.fillRect(rect(), QColor(0, 0, 0, 150));
        p.setPen(QColor(255, 110, 110));
        p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap, error_);
    }
}

void Viewer::drawStrokes(QPainter& p) const {
    const double scale = transform_.scale();
    auto drawStroke = [&](const QVector<QPointF>& pts, double radius, const QColor& c) {
        if (pts.isEmpty()) return;
        p.setPen(QPen(c, std::max(1.0, 2 * radius * scale), Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
        if (pts.size() == 1) return p.drawPoint(toWidget(pts[0]));
        QPainterPath path(toWidget(pts[0]));
        for (int i = 1; i < pts.size(); ++i) path.lineTo(toWidget(pts[i]));
        p.drawPath(path);
    };
    if (painting() && strokes_.is_object() && !image_.isNull()) {
        for (int g = 0; g < 2; ++g) {
            const std::string name = groups_[size_t(g)].toStdString();
            if (!strokes_.contains(name) || !strokes_[name].is_array()) continue;
            for (const auto& s : strokes_[name]) {
                if (!s.is_object()) continue;
                QVector<QPointF> pts;
                if (s.contains("points") && s["points"].is_array())
                    for (const auto& pt : s["points"])
                        if (pt.is_array() && pt.size() == 2 && pt[0].is_number() && pt[1].is_number())
                            pts << QPointF(pt[0].get<double>(), pt[1].get<double>());
                const auto radius = s.find("radius");
                drawStroke(pts, radius != s.end() && radius->is_number() ? radius->get<double>() : 6.0, kGroupColor[g]);
            }
        }
    }
    if (paintingGroup_ >= 0) drawStroke(points_, radius_, kGroupColor[paintingGroup_].lighter(130));
}

void Viewer::drawWipe(QPainter& p) const {
    const double x = wipeLineWidgetX();
    const QRectF r = imageRect();
    p.setPen(QPen(QColor(0, 0, 0, 160), 3));
    p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
    p.setPen(QPen(QColor(255, 210, 60), 1));
    p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
    p.setBrush(QColor(255, 210, 60));
    const double mid = std::clamp((r.top() + r.bottom()) / 2, 8.0, height() - 8.0);
    p.drawEllipse(QPointF(x, mid), 5, 5);  // the handle
    // Which side is which, on dark tags at the top of the view.
    QFont f = p.font();
    f.setBold(true);
    p.setFont(f);
    const QFontMetricsF fm(f);
    const double top = std::max(r.top(), 0.0) + 6;
    auto tag = [&](const QString& text, bool left) {
        const double w = fm.horizontalAdvance(text) + 10, h = fm.height() + 4;
        const QRectF box(left ? x - 6 - w : x + 6, top, w, h);
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(0, 0, 0, 170));
        p.drawRoundedRect(box, 3, 3);
        p.setPen(QColor(255, 210, 60));
        p.drawText(box, Qt::AlignCenter, text);
    };
    tag("A  " + QString::fromStdString(wipe_.a), true);
    tag("B  " + QString::fromStdString(wipe_.b), false);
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
    lastPos_ = e->localPos();
    const bool alt = e->modifiers() & Qt::AltModifier;
    if (e->button() == Qt::MiddleButton || (alt && e->button() == Qt::LeftButton)) {
        drag_ = Drag::Pan;  // middle drag, or Alt + left as in Nuke
        setCursor(Qt::ClosedHandCursor);
        return e->accept();
    }
    if (e->button() == Qt::LeftButton && wipeActive() && nodes::Wipe::grabs(e->localPos().x(), wipeLineWidgetX())) {
        drag_ = Drag::Wipe;
        return e->accept();
    }
    if (!painting() || image_.isNull() || !imageRect().contains(e->localPos())) return QWidget::mousePressEvent(e);
    if (e->button() != Qt::LeftButton && e->button() != Qt::RightButton) return QWidget::mousePressEvent(e);
    if (e->modifiers() & Qt::ControlModifier) {
        // Erase: the hit test is the nodes/ stroke logic's; a few screen pixels of slack.
        emit strokeEraseRequested(toImage(e->localPos()), 3.0 / transform_.scale());
        return e->accept();
    }
    const bool second = e->button() == Qt::RightButton || (e->modifiers() & Qt::ShiftModifier);
    drag_ = Drag::Paint;
    paintingGroup_ = second ? 1 : 0;
    points_.clear();
    addPoint(e->localPos());
    e->accept();
}

void Viewer::mouseMoveEvent(QMouseEvent* e) {
    cursor_ = e->localPos();
    switch (drag_) {
        case Drag::Pan:
            transform_ = transform_.panned(vec(e->localPos() - lastPos_));
            fitted_ = false;
            break;
        case Drag::Wipe:
            wipe_.position = nodes::Wipe::positionAt(toImage(e->localPos()).x(), image_.width());
            emit wipeMoved(wipe_.position);
            break;
        case Drag::Paint:
            if (paintingGroup_ >= 0) addPoint(e->localPos());
            break;
        case Drag::None: break;
    }
    lastPos_ = e->localPos();
    update();  // the brush circle
}

void Viewer::mouseReleaseEvent(QMouseEvent* e) {
    const Drag was = drag_;
    drag_ = Drag::None;
    unsetCursor();
    if (was != Drag::Paint || paintingGroup_ < 0) return QWidget::mouseReleaseEvent(e);
    addPoint(e->localPos());
    const QString group = groups_[size_t(paintingGroup_)];
    const QVector<QPointF> pts = points_;
    paintingGroup_ = -1;
    points_.clear();
    update();
    emit strokePainted(group, pts, radius_);
}

void Viewer::wheelEvent(QWheelEvent* e) {
    const int delta = e->angleDelta().y();
    if (delta == 0 || image_.isNull()) return QWidget::wheelEvent(e);
    zoomAbout(e->position(), nodes::wheelZoomFactor(delta));
    cursor_ = e->position();
    e->accept();
}

void Viewer::leaveEvent(QEvent*) {
    cursor_ = {-1, -1};
    update();
}

}  // namespace envy::gui
