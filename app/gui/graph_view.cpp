#include "app/gui/graph_view.h"

#include <QAction>
#include <QClipboard>
#include <QGraphicsSceneContextMenuEvent>
#include <QGraphicsSceneMouseEvent>
#include <QGuiApplication>
#include <QKeyEvent>
#include <QMenu>
#include <QPainter>
#include <QScrollBar>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

#include "app/gui/document.h"
#include "app/gui/node_search_popup.h"
#include "nodes/graph_clipboard.h"
#include "nodes/graph_navigation.h"
#include "nodes/node_search.h"

namespace envy::gui {

using namespace envy::nodes;

namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }

QColor portColor(PortType t) {
    switch (t) {
        case PortType::EnvMap: return QColor(230, 180, 60);
        case PortType::Layers: return QColor(90, 170, 230);
        case PortType::Image: return QColor(120, 210, 120);
        case PortType::Scene: return QColor(200, 120, 220);
    }
    return Qt::gray;
}

/// Reach of a port dot for the mouse, in scene units (larger than the dot: easier to hit).
constexpr double kPortReach = 9;
/// How far each paste (or duplicate) of the same nodes lands from the last, in scene units.
constexpr double kPasteStep = 40;
/// Between the lanes of wires from different outputs, in scene units.
constexpr double kLaneSpacing = 5;

nodes::Box boxOf(const QRectF& r) { return {{r.left(), r.top()}, {r.right(), r.bottom()}}; }

}  // namespace

// ---- NodeItem ----

NodeItem::NodeItem(const Node& node) : id_(node.id), type_(node.type) {
    setFlags(ItemIsMovable | ItemIsSelectable | ItemSendsGeometryChanges);
    setPos(node.position.x, node.position.y);
    setToolTip(qs(node.type->id + "\n" + node.type->doc));
    setZValue(1);
}

QRectF NodeItem::boundingRect() const {
    const size_t ports = std::max(type_->inputs.size(), type_->outputs.size());
    return QRectF(-kPortRadius, 0, kWidth + 2 * kPortRadius, kHeader + kPortStep * double(ports) + 4);
}

QPointF NodeItem::inputPos(const std::string& port) const {
    const int i = type_->inputIndex(port);
    return mapToScene(0, kHeader + kPortStep * (std::max(i, 0) + 0.5));
}

QPointF NodeItem::outputPos(const std::string& port) const {
    const int i = type_->outputIndex(port);
    return mapToScene(kWidth, kHeader + kPortStep * (std::max(i, 0) + 0.5));
}

std::string NodeItem::outputAt(QPointF p) const {
    for (const PortSpec& s : type_->outputs)
        if (QLineF(p, outputPos(s.name)).length() <= kPortReach) return s.name;
    return {};
}

std::string NodeItem::inputAt(QPointF p) const {
    for (const PortSpec& s : type_->inputs)
        if (QLineF(p, inputPos(s.name)).length() <= kPortReach) return s.name;
    return {};
}

void NodeItem::setFailed(bool failed) {
    if (failed_ == failed) return;
    failed_ = failed;
    update();
}

void NodeItem::setViewed(bool viewed) {
    if (viewed_ == viewed) return;
    viewed_ = viewed;
    update();
}

void NodeItem::setWarnings(const QStringList& warnings) {
    if (warnings_ == warnings) return;
    warnings_ = warnings;
    setToolTip(warnings_.isEmpty() ? QString() : "Warnings:\n" + warnings_.join("\n"));
    update();
}

void NodeItem::paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) {
    const QRectF body(0, 0, kWidth, boundingRect().height());
    p->setRenderHint(QPainter::Antialiasing);
    QPen border(failed_ ? QColor(230, 40, 40) : isSelected() ? QColor(255, 200, 60) : QColor(20, 20, 20));
    border.setWidthF(failed_ || isSelected() ? 2.5 : 1.0);
    p->setPen(border);
    p->setBrush(QColor(60, 62, 66));
    p->drawRoundedRect(body, 5, 5);
    p->fillRect(QRectF(1, 1, kWidth - 2, kHeader - 2), viewed_ ? QColor(70, 100, 70) : QColor(80, 82, 88));
    p->setPen(Qt::white);
    QFont f = p->font();
    f.setBold(true);
    p->setFont(f);
    p->drawText(QRectF(6, 2, kWidth - 12, 18), Qt::AlignLeft | Qt::AlignVCenter, qs(id_) + (viewed_ ? "  [view]" : ""));
    f.setBold(false);
    f.setPointSizeF(f.pointSizeF() * 0.85);
    p->setFont(f);
    p->setPen(QColor(200, 200, 200));
    p->drawText(QRectF(6, 18, kWidth - 12, 16), Qt::AlignLeft | Qt::AlignVCenter, qs(type_->displayName));
    auto drawPorts = [&](const std::vector<PortSpec>& ports, double x, Qt::Alignment align) {
        for (size_t i = 0; i < ports.size(); ++i) {
            const double y = kHeader + kPortStep * (double(i) + 0.5);
            p->setPen(Qt::black);
            p->setBrush(portColor(ports[i].type));
            p->drawEllipse(QPointF(x, y), kPortRadius, kPortRadius);
            p->setPen(QColor(220, 220, 220));
            p->drawText(QRectF(10, y - 8, kWidth - 20, 16), align | Qt::AlignVCenter, qs(ports[i].name));
        }
    };
    drawPorts(type_->inputs, 0, Qt::AlignLeft);
    drawPorts(type_->outputs, kWidth, Qt::AlignRight);
    if (!warnings_.isEmpty()) {
        // The warning badge, top right of the header (docs/gui.md, "Progress and messages").
        const QRectF badge(kWidth - 40, 3, 36, 15);
        p->setPen(Qt::NoPen);
        p->setBrush(QColor(230, 170, 40));
        p->drawRoundedRect(badge, 7, 7);
        p->setPen(Qt::black);
        QFont bf = p->font();
        bf.setBold(true);
        p->setFont(bf);
        p->drawText(badge, Qt::AlignCenter, QString("\u26A0 %1").arg(warnings_.size()));
    }
}

QVariant NodeItem::itemChange(GraphicsItemChange change, const QVariant& value) {
    if (change == ItemPositionHasChanged && scene())
        if (auto* s = dynamic_cast<GraphScene*>(scene())) s->nodeItemMoved(id_);
    return QGraphicsItem::itemChange(change, value);
}

// ---- EdgeItem ----

EdgeItem::EdgeItem(Connection c) : c_(std::move(c)) {
    setPen(QPen(QColor(200, 200, 200), 2));
    setZValue(0);
    setToolTip(qs(c_.from.str() + " → " + c_.to.str()));
}

void EdgeItem::track(const NodeItem* from, const NodeItem* to, const std::vector<const NodeItem*>& others, double spread) {
    if (!from || !to) return;
    const QPointF a = from->outputPos(c_.from.port), b = to->inputPos(c_.to.port);
    std::vector<nodes::Box> obstacles;
    for (const NodeItem* n : others)
        if (n != from && n != to) obstacles.push_back(boxOf(n->sceneBoundingRect().adjusted(-2, -2, 2, 2)));
    QPainterPath path(a);
    for (const Cubic& c : routeWire({a.x(), a.y()}, {b.x(), b.y()}, obstacles, spread))
        path.cubicTo(QPointF(c[1].x, c[1].y), QPointF(c[2].x, c[2].y), QPointF(c[3].x, c[3].y));
    setPath(path);
}

// ---- GraphScene ----

GraphScene::GraphScene(Document& doc, QObject* parent) : QGraphicsScene(parent), doc_(doc) {
    setBackgroundBrush(QColor(40, 40, 42));
    doc_.graph().addObserver(this);
    connect(this, &QGraphicsScene::selectionChanged, this, [this] { syncSelectionToDocument(); });
    connect(&doc_, &Document::selectionChanged, this, [this] { syncSelectionFromDocument(); });
    connect(&doc_, &Document::viewedChanged, this, [this] {
        const std::string v = doc_.viewed();
        for (auto& [id, item] : nodes_) item->setViewed(id == v);
    });
    rebuild();
}

GraphScene::~GraphScene() { doc_.graph().removeObserver(this); }

const NodeRegistry& GraphScene::registry() const { return doc_.graph().registry(); }

NodeItem* GraphScene::nodeItem(const std::string& id) const {
    auto it = nodes_.find(id);
    return it == nodes_.end() ? nullptr : it->second;
}

void GraphScene::rebuild() {
    syncing_ = true;
    clear();  // deletes every item, the drag line included
    dragLine_ = nullptr;
    nodes_.clear();
    edges_.clear();
    failed_.clear();
    for (const auto& [id, node] : doc_.graph().data().nodes) {
        auto* item = new NodeItem(*node);
        addItem(item);
        nodes_[id] = item;
    }
    for (const Connection& c : doc_.graph().data().connections()) addEdge(c);
    retrackAll();  // once: each route depends on every node
    const std::string v = doc_.viewed();
    for (auto& [id, item] : nodes_) item->setViewed(id == v);
    syncing_ = false;
}

void GraphScene::addEdge(const Connection& c) {
    auto* e = new EdgeItem(c);
    addItem(e);
    edges_[c.to] = e;
}

void GraphScene::nodeAdded(const Graph& g, const std::string& id) {
    auto* item = new NodeItem(*g.data().findNode(id));
    addItem(item);
    nodes_[id] = item;
    item->setViewed(id == doc_.viewed());
    retrackAll();
}

void GraphScene::nodeRemoved(const Graph&, const std::string& id) {
    if (NodeItem* item = nodeItem(id)) {
        nodes_.erase(id);
        syncing_ = true;
        delete item;
        syncing_ = false;
        retrackAll();
    }
    if (failed_ == id) failed_.clear();
}

void GraphScene::nodeMoved(const Graph& g, const std::string& id) {
    NodeItem* item = nodeItem(id);
    const Node* n = g.data().findNode(id);
    if (item && n && item->pos() != QPointF(n->position.x, n->position.y)) item->setPos(n->position.x, n->position.y);
}

void GraphScene::connectionAdded(const Graph&, const Connection& c) {
    addEdge(c);
    retrackAll();  // a new output may shift the other outputs' lanes
}

void GraphScene::connectionRemoved(const Graph&, const Connection& c) {
    auto it = edges_.find(c.to);
    if (it == edges_.end()) return;
    delete it->second;
    edges_.erase(it);
}

void GraphScene::graphReset(const Graph&) { rebuild(); }

void GraphScene::nodeItemMoved(const std::string&) {
    // Any wire may have to go around the moved node, not only its own.
    retrackAll();
}

void GraphScene::retrackAll() {
    std::vector<const NodeItem*> others;
    for (const auto& [id, n] : nodes_) others.push_back(n);
    // Each output's wires share a lane offset of their own (a bus per output, as in Nuke),
    // so wires from different outputs never run on top of each other.
    std::map<Endpoint, int> lane;
    for (auto& [to, e] : edges_) lane.emplace(e->connection().from, int(lane.size()));
    for (auto& [to, e] : edges_)
        e->track(nodeItem(e->connection().from.node), nodeItem(e->connection().to.node), others,
                 kLaneSpacing * (lane[e->connection().from] % 8));
}

void GraphScene::setFailedNode(const std::string& id) {
    if (NodeItem* old = nodeItem(failed_)) old->setFailed(false);
    failed_ = id;
    if (NodeItem* item = nodeItem(id)) item->setFailed(true);
}

void GraphScene::setWarnings(const std::map<std::string, QStringList>& byNode) {
    for (auto& [id, item] : nodes_) {
        auto it = byNode.find(id);
        item->setWarnings(it == byNode.end() ? QStringList() : it->second);
    }
}

bool GraphScene::connectPorts(const Endpoint& from, const Endpoint& to) {
    try {
        doc_.graph().connect(from, to);
        return true;
    } catch (const std::exception& e) {
        emit message(QString("cannot connect %1 to %2: %3").arg(qs(from.str()), qs(to.str()), e.what()));
        return false;
    }
}

std::string GraphScene::addNodeAt(const std::string& typeId, QPointF pos) {
    try {
        const std::string id = doc_.graph().addNode(typeId, "", glm::dvec2(pos.x(), pos.y()));
        doc_.select(id);
        return id;
    } catch (const std::exception& e) {
        emit message(QString("cannot add %1: %2").arg(qs(typeId), e.what()));
        return {};
    }
}

std::string GraphScene::addNodeAfterSelection(const std::string& typeId, QPointF pos) {
    const std::string after = doc_.selected();
    const NodeType* type = doc_.graph().registry().find(typeId);
    const std::string id = addNodeAt(typeId, pos);
    if (id.empty() || !type) return id;
    if (auto c = connectionAfter(doc_.graph().data(), after, *type)) {
        c->to.node = id;
        connectPorts(c->from, c->to);
    }
    return id;
}

void GraphScene::removeSelected() {
    std::vector<std::string> ids = selectedIds();
    if (ids.empty() && !doc_.selected().empty()) ids.push_back(doc_.selected());
    for (const std::string& id : ids) try {
            doc_.graph().removeNode(id);
        } catch (const std::exception& e) {
            emit message(e.what());
        }
}

std::vector<std::string> GraphScene::selectedIds() const {
    std::vector<std::string> ids;
    for (QGraphicsItem* item : selectedItems())
        if (auto* n = dynamic_cast<NodeItem*>(item)) ids.push_back(n->id());
    std::sort(ids.begin(), ids.end());
    return ids;
}

void GraphScene::selectOnly(const std::vector<std::string>& ids) {
    syncing_ = true;
    clearSelection();
    for (const std::string& id : ids)
        if (NodeItem* n = nodeItem(id)) n->setSelected(true);
    syncing_ = false;
    doc_.select(ids.empty() ? std::string() : ids.front());
}

bool GraphScene::copySelection() {
    const std::vector<std::string> ids = selectedIds();
    if (ids.empty()) {
        emit message("nothing to copy: select nodes first");
        return false;
    }
    const std::string text = copyFragment(doc_.graph().data(), ids);
    QGuiApplication::clipboard()->setText(qs(text));
    lastPasted_ = text;  // the first paste lands one step beside the originals
    pasteCount_ = 0;
    emit message(QString("copied %1 node%2").arg(ids.size()).arg(ids.size() == 1 ? "" : "s"));
    return true;
}

bool GraphScene::cutSelection() {
    if (!copySelection()) return false;
    removeSelected();
    pasteCount_ = -1;  // pasted back where they were
    return true;
}

std::vector<std::string> GraphScene::paste() {
    const std::string text = QGuiApplication::clipboard()->text().toStdString();
    if (text.empty()) {
        emit message("nothing to paste: the clipboard is empty");
        return {};
    }
    if (text != lastPasted_) {
        lastPasted_ = text;
        pasteCount_ = -1;
    }
    try {
        const double step = kPasteStep * (pasteCount_ + 1);
        std::vector<std::string> ids = pasteFragment(doc_.graph(), text, {step, step});
        ++pasteCount_;
        selectOnly(ids);
        emit message(QString("pasted %1 node%2").arg(ids.size()).arg(ids.size() == 1 ? "" : "s"));
        return ids;
    } catch (const std::exception& e) {
        emit message(QString("cannot paste: the clipboard holds no graph fragment (%1)").arg(QString(e.what()).section('\n', 0, 0)));
        return {};
    }
}

std::vector<std::string> GraphScene::duplicateSelection() {
    const std::vector<std::string> ids = selectedIds();
    if (ids.empty()) {
        emit message("nothing to duplicate: select nodes first");
        return {};
    }
    std::vector<std::string> fresh = pasteFragment(doc_.graph(), copyFragment(doc_.graph().data(), ids), {kPasteStep, kPasteStep});
    selectOnly(fresh);
    return fresh;
}

NodeItem* GraphScene::nodeItemAt(QPointF p) const {
    for (QGraphicsItem* item : items(p))
        if (auto* n = dynamic_cast<NodeItem*>(item)) return n;
    return nullptr;
}

void GraphScene::syncSelectionToDocument() {
    if (syncing_) return;
    std::string id;
    for (QGraphicsItem* item : selectedItems())
        if (auto* n = dynamic_cast<NodeItem*>(item)) {
            if (n->id() == doc_.selected()) {  // keeps the current one while more are added
                id = n->id();
                break;
            }
            if (id.empty()) id = n->id();
        }
    syncing_ = true;
    doc_.select(id);
    syncing_ = false;
}

void GraphScene::syncSelectionFromDocument() {
    if (syncing_) return;
    // The Document knows one node; a multiple selection that holds it stays as it is.
    if (NodeItem* item = nodeItem(doc_.selected()); item && item->isSelected()) return;
    syncing_ = true;
    clearSelection();
    if (NodeItem* item = nodeItem(doc_.selected())) item->setSelected(true);
    syncing_ = false;
}

void GraphScene::mousePressEvent(QGraphicsSceneMouseEvent* e) {
    if (e->button() == Qt::LeftButton)
        if (NodeItem* n = nodeItemAt(e->scenePos())) {
            const std::string out = n->outputAt(e->scenePos());
            if (!out.empty()) {  // start a connection instead of moving the node
                dragFrom_ = {n->id(), out};
                dragLine_ = addPath(QPainterPath(), QPen(QColor(255, 220, 120), 2, Qt::DashLine));
                dragLine_->setZValue(2);
                e->accept();
                return;
            }
        }
    QGraphicsScene::mousePressEvent(e);
}

void GraphScene::mouseMoveEvent(QGraphicsSceneMouseEvent* e) {
    if (dragLine_) {
        const NodeItem* from = nodeItem(dragFrom_.node);
        QPainterPath path(from ? from->outputPos(dragFrom_.port) : e->scenePos());
        path.lineTo(e->scenePos());
        dragLine_->setPath(path);
        return;
    }
    QGraphicsScene::mouseMoveEvent(e);
}

void GraphScene::mouseReleaseEvent(QGraphicsSceneMouseEvent* e) {
    if (dragLine_) {
        delete dragLine_;
        dragLine_ = nullptr;
        if (NodeItem* n = nodeItemAt(e->scenePos())) {
            const std::string in = n->inputAt(e->scenePos());
            if (!in.empty()) connectPorts(dragFrom_, {n->id(), in});
            else emit message("drop a connection on an input port (the dots on a node's left)");
        }
        return;
    }
    QGraphicsScene::mouseReleaseEvent(e);
    // A drag ends: store the positions that changed (one mutation per node and drag).
    for (auto& [id, item] : nodes_) {
        const Node* n = doc_.graph().data().findNode(id);
        if (n && QPointF(n->position.x, n->position.y) != item->pos()) {
            try {
                doc_.graph().setPosition(id, glm::dvec2(item->pos().x(), item->pos().y()));
            } catch (const std::exception& ex) {
                emit message(ex.what());
            }
        }
    }
}

void GraphScene::keyPressEvent(QKeyEvent* e) {
    if ((e->key() == Qt::Key_Delete || e->key() == Qt::Key_Backspace) && !focusItem()) {
        removeSelected();
        return;
    }
    QGraphicsScene::keyPressEvent(e);
}

void GraphScene::contextMenuEvent(QGraphicsSceneContextMenuEvent* e) {
    QMenu menu;
    QMenu* add = menu.addMenu("Add node");
    std::map<std::string, QMenu*> categories;
    for (const NodeType* t : doc_.graph().registry().types()) {
        QMenu*& sub = categories[t->category.empty() ? "Other" : t->category];
        if (!sub) sub = add->addMenu(qs(t->category.empty() ? "Other" : t->category));
        QAction* a = sub->addAction(qs(t->displayName));
        a->setToolTip(qs(t->id));
        const std::string typeId = t->id;
        const QPointF pos = e->scenePos();
        connect(a, &QAction::triggered, this, [this, typeId, pos] { addNodeAt(typeId, pos); });
    }
    if (NodeItem* n = nodeItemAt(e->scenePos())) {
        const std::string id = n->id();
        menu.addAction(QString("Delete %1").arg(qs(id)), this, [this, id] {
            doc_.select(id);
            removeSelected();
        });
        const std::string in = n->inputAt(e->scenePos());
        if (!in.empty() && doc_.graph().data().sourceOf({id, in}))
            menu.addAction(QString("Disconnect %1.%2").arg(qs(id), qs(in)), this, [this, id, in] { doc_.graph().disconnect({id, in}); });
    }
    menu.exec(e->screenPos());
}

// ---- GraphView ----

GraphView::GraphView(GraphScene* scene, QWidget* parent) : QGraphicsView(scene, parent), scene_(scene) {
    setRenderHint(QPainter::Antialiasing);
    setDragMode(QGraphicsView::RubberBandDrag);
    // An unbounded canvas, as in Nuke: navigation is zoom, pan and frame, not scroll bars.
    setSceneRect(-1e5, -1e5, 2e5, 2e5);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setTransformationAnchor(QGraphicsView::NoAnchor);
    setViewportUpdateMode(QGraphicsView::FullViewportUpdate);  // routed wires span the view
    setFocusPolicy(Qt::StrongFocus);

    search_ = new NodeSearchPopup(scene->registry(), this);
    connect(search_, &NodeSearchPopup::chosen, this, [this](const std::string& typeId) {
        scene_->addNodeAfterSelection(typeId, searchAt_);
    });

    auto action = [this](const char* text, QList<QKeySequence> keys, auto slot) {
        auto* a = new QAction(text, this);
        a->setShortcuts(keys);
        a->setShortcutContext(Qt::WidgetWithChildrenShortcut);  // only in the node editor
        connect(a, &QAction::triggered, this, slot);
        addAction(a);
        editActions_.push_back(a);
    };
    action("&Copy nodes", {QKeySequence("Ctrl+C")}, [this] { scene_->copySelection(); });
    action("Cu&t nodes", {QKeySequence("Ctrl+X")}, [this] { scene_->cutSelection(); });
    action("&Paste nodes", {QKeySequence("Ctrl+V")}, [this] { scene_->paste(); });
    action("D&uplicate nodes", {QKeySequence("Ctrl+D"), QKeySequence("Alt+D")}, [this] { scene_->duplicateSelection(); });
    // F itself is the viewer menu's Fit, which frames the nodes while the node graph has the
    // focus (viewer_bar.cpp): two F shortcuts would be ambiguous and neither would fire.
    action("&Frame selected (or all)\tF", {}, [this] { frameSelection(); });
}

void GraphView::zoomAbout(double z, QPoint anchor) {
    const QPointF before = mapToScene(anchor);
    setTransform(QTransform::fromScale(z, z));
    // Scroll by where that point went: within half a pixel (scroll positions are whole).
    const QPointF drift = viewportTransform().map(before) - QPointF(anchor);
    horizontalScrollBar()->setValue(horizontalScrollBar()->value() + int(std::lround(drift.x())));
    verticalScrollBar()->setValue(verticalScrollBar()->value() + int(std::lround(drift.y())));
}

void GraphView::frameItems(const QList<QGraphicsItem*>& items) {
    std::vector<nodes::Box> boxes;
    for (QGraphicsItem* item : items)
        if (dynamic_cast<NodeItem*>(item)) boxes.push_back(boxOf(item->sceneBoundingRect()));
    if (boxes.empty()) return;
    const Framing f = frameBoxes(boxes, {double(viewport()->width()), double(viewport()->height())});
    setTransform(QTransform::fromScale(f.zoom, f.zoom));
    centerOn(f.center.x, f.center.y);
}

void GraphView::frameSelection() {
    framePending_ = false;
    const QList<QGraphicsItem*> sel = scene_->selectedItems();
    frameItems(sel.isEmpty() ? scene_->items() : sel);
}

void GraphView::frameAll() { frameItems(scene_->items()); }

void GraphView::frameAllSoon() {
    framePending_ = true;
    frameAll();
}

void GraphView::resizeEvent(QResizeEvent* e) {
    QGraphicsView::resizeEvent(e);
    if (framePending_) frameAll();
}

QPoint GraphView::cursorOrCenter() const {
    const QPoint p = viewport()->mapFromGlobal(QCursor::pos());
    return viewport()->rect().contains(p) ? p : viewport()->rect().center();
}

void GraphView::openSearch(QPoint at) {
    searchAt_ = mapToScene(at);
    search_->popUp(viewport()->mapTo(this, at));
}

bool GraphView::event(QEvent* e) {
    // Tab would move the focus to the next widget: in the node editor it opens the search.
    if (e->type() == QEvent::KeyPress && static_cast<QKeyEvent*>(e)->key() == Qt::Key_Tab &&
        static_cast<QKeyEvent*>(e)->modifiers() == Qt::NoModifier) {
        openSearch(cursorOrCenter());
        return true;
    }
    return QGraphicsView::event(e);
}

void GraphView::wheelEvent(QWheelEvent* e) {
    framePending_ = false;
    zoomAbout(zoomAfterWheel(zoom(), e->angleDelta().y()), e->position().toPoint());
    e->accept();
}

void GraphView::mousePressEvent(QMouseEvent* e) {
    framePending_ = false;  // the user works in the view: a resize no longer re-frames it
    if (e->button() == Qt::MiddleButton) {
        panning_ = true;
        panLast_ = e->pos();
        viewport()->setCursor(Qt::ClosedHandCursor);
        e->accept();
        return;
    }
    QGraphicsView::mousePressEvent(e);
}

void GraphView::mouseMoveEvent(QMouseEvent* e) {
    if (panning_) {
        const QPoint d = e->pos() - panLast_;
        panLast_ = e->pos();
        horizontalScrollBar()->setValue(horizontalScrollBar()->value() - d.x());
        verticalScrollBar()->setValue(verticalScrollBar()->value() - d.y());
        e->accept();
        return;
    }
    QGraphicsView::mouseMoveEvent(e);
}

void GraphView::mouseReleaseEvent(QMouseEvent* e) {
    if (panning_ && e->button() == Qt::MiddleButton) {
        panning_ = false;
        viewport()->unsetCursor();
        e->accept();
        return;
    }
    QGraphicsView::mouseReleaseEvent(e);
}

}  // namespace envy::gui
