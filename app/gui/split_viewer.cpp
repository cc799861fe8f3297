#include "app/gui/split_viewer.h"

#include <QEvent>
#include <QMouseEvent>

#include <cmath>

#include "app/gui/map_view_bar.h"
#include "app/gui/preview.h"
#include "app/gui/viewer.h"

namespace envy::gui {

using namespace envy::nodes;

namespace {

constexpr int kHoverTexels = 8;  ///< the light texels marked for a hovered pixel

QString rgbText(const Rgb& c) { return QString("%1 %2 %3").arg(c.r, 0, 'g', 4).arg(c.g, 0, 'g', 4).arg(c.b, 0, 'g', 4); }

QString angleText(const Vec3& d) {
    const Vec2 ae = azimuthElevation(d);
    return QString("az %1° el %2°").arg(ae.x, 0, 'f', 1).arg(ae.y, 0, 'f', 1);
}

}  // namespace

SplitViewer::SplitViewer(Viewer& viewer, Preview& preview, MapViewBar& bar, QWidget* parent)
    : QSplitter(Qt::Horizontal, parent), viewer_(viewer), preview_(preview), bar_(bar), pixelQuery_(preview.evaluator()) {
    map_ = new MapViewWidget;
    mapPreview_ = std::make_unique<MapPreview>(preview_);
    readout_ = new QLabel;
    readout_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    addWidget(&viewer_);
    addWidget(map_);
    setStretchFactor(0, 1);
    setStretchFactor(1, 1);
    setChildrenCollapsible(false);
    viewer_.setMouseTracking(true);  // hover readouts
    viewer_.installEventFilter(this);
    connect(mapPreview_.get(), &MapPreview::updated, this, [this](const MapPreviewUpdate& u) { onMap(u); });
    connect(map_, &MapViewWidget::hovered, this, [this](QPointF p) { hoverMap(p); });
    connect(map_, &MapViewWidget::hoverLeft, this, [this] { readout_->clear(); });
    connect(&preview_, &Preview::updated, this, [this](const PreviewUpdate& u) {
        shownRender_ = u.error.isEmpty() ? u.value : nullptr;
        shownRenderNode_ = u.node;
        // The map waited for the render (see request()): now its upstream is computed or cached.
        if (mapAfterRender_ && u.node.toStdString() == plan_.renderNode) {
            mapAfterRender_ = false;
            requestMap();
        }
    });
    connect(&bar_, &MapViewBar::changed, this, [this] {
        map_->setVisible(bar_.mapShown());
        if (graph_) request(*graph_, node_, output_, strokeNode_, frame_);  // the layer changes the render too
    });
}

SplitViewer::~SplitViewer() {
    viewer_.removeEventFilter(this);
    shutdown();
}

void SplitViewer::shutdown() {
    mapPreview_.reset();  // cancels and joins its worker
    graph_ = nullptr;
}

void SplitViewer::request(const Graph& graph, const std::string& node, const std::string& output,
                          const std::string& strokeNode, int frame) {
    graph_ = &graph;
    node_ = node;
    output_ = output;
    strokeNode_ = strokeNode;
    frame_ = frame;
    try {
        plan_ = planView(graph.snapshot(), node, output, bar_.settings().layer, strokeNode);
    } catch (const std::exception& e) {
        clear(QString::fromStdString(e.what()));
        return;
    }
    if (plan_.renderNode.empty()) {
        preview_.cancel();
        viewer_.setImage({});
        viewer_.setError(QString::fromStdString(plan_.renderNote));
    } else {
        preview_.request(plan_.graph, graph.revision(), plan_.renderNode, "image", frame);
        if (!plan_.renderNote.empty()) readout_->setText(QString::fromStdString(plan_.renderNote));
        // The map is asked for once the render's result is in. Both share one evaluator and
        // mostly one upstream: asked at once, the map's worker could start a transport
        // precompute that the render then waits on, with no progress shown and a Cancel that
        // does not reach it. Afterwards the map's inputs come from the cache.
        mapAfterRender_ = true;
        if (mapPreview_) mapPreview_->cancel();
        return;
    }
    requestMap();
}

void SplitViewer::clear(const QString& why) {
    graph_ = nullptr;
    plan_ = {};
    if (mapPreview_) mapPreview_->cancel();
    map_->setView({}, nullptr);
    map_->setError(why);
    map_->setHighlight({});
}

void SplitViewer::requestMap() {
    if (!mapPreview_) return;
    if (!bar_.mapShown()) return mapPreview_->cancel();
    if (plan_.mapNode.empty()) {
        mapPreview_->cancel();
        map_->setView({}, nullptr);
        map_->setError(QString::fromStdString(plan_.mapNote));
        return;
    }
    MapViewSettings s = bar_.settings();
    s.size = 256;  // 512×256: finer than the edit maps (128² per face) and cheap to redraw
    mapPreview_->request(plan_.graph, plan_.mapNode, plan_.mapOutput, plan_.deltaNode, frame_, s);
}

void SplitViewer::onMap(const MapPreviewUpdate& u) {
    if (!u.error.isEmpty()) {
        map_->setError(u.error);  // the last map stays under the message
        return;
    }
    map_->setError("");
    map_->setView(u.image, u.view);
    // The overlays' note replaces the last one (and only that: not a hover readout).
    const QString note = u.view ? QString::fromStdString(u.view->note) : QString();
    if (!note.isEmpty()) readout_->setText(note);
    else if (!lastNote_.isEmpty() && readout_->text() == lastNote_) readout_->clear();
    lastNote_ = note;
}

bool SplitViewer::eventFilter(QObject* watched, QEvent* e) {
    if (watched == &viewer_) {
        if (e->type() == QEvent::MouseMove) {
            auto* m = static_cast<QMouseEvent*>(e);
            if (m->buttons() == Qt::NoButton) hoverRender(viewer_.toImage(m->localPos()));
        } else if (e->type() == QEvent::Leave) {
            map_->setHighlight({});
            readout_->clear();
        }
    }
    return QSplitter::eventFilter(watched, e);
}

void SplitViewer::hoverRender(QPointF p) {
    auto img = valueAs<ImageValue>(shownRender_);
    if (!img || shownRenderNode_.toStdString() != plan_.renderNode || viewer_.image().isNull()) return;
    const int x = int(std::floor(p.x())), y = int(std::floor(p.y()));
    const ImageRgb& linear = img->image();
    if (x < 0 || y < 0 || x >= linear.width || y >= linear.height) {
        map_->setHighlight({});
        return;
    }
    QString text = QString("render (%1, %2): %3").arg(x).arg(y).arg(rgbText(linear.at(x, y)));
    std::vector<std::pair<Vec3, float>> marks;
    try {
        if (auto l = pixelQuery_.query(*plan_.graph, plan_.renderNode, frame_, x, y, kHoverTexels)) {
            for (const TexelShare& t : l->top) marks.emplace_back(t.direction, t.share);
            if (!l->top.empty())
                text += QString(" · lit most from %1 (%2%); %3 texels give %4%")
                            .arg(angleText(l->top[0].direction))
                            .arg(100 * l->top[0].share, 0, 'f', 1)
                            .arg(l->top.size())
                            .arg(100 * l->topShare, 0, 'f', 1);
            else
                text += " · no light reaches it";
        }
    } catch (const std::exception& e) {
        text += " · " + QString::fromStdString(e.what());
    }
    map_->setHighlight(std::move(marks));
    readout_->setText(text);
}

void SplitViewer::hoverMap(QPointF p) {
    const auto& view = map_->view();
    if (!view) return;
    if (auto r = readMap(*view, Vec2(float(p.x()), float(p.y()))))
        readout_->setText(QString("map %1 · texel %2 · radiance %3").arg(angleText(r->direction)).arg(r->texel).arg(rgbText(r->radiance)));
    else
        readout_->clear();
}

}  // namespace envy::gui
