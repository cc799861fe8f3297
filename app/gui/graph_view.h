#pragma once
/// \file The node editor: a QGraphicsScene that observes the Graph (one item per node at its
/// position, port dots, one curve per connection) and turns gestures into Graph mutations —
/// dragging a node (setPosition on release), dragging from an output port to an input port
/// (connect), Delete (removeNode), the context menu's "Add node". The scene never changes
/// itself in answer to a gesture: it mutates the Graph and follows what the observer says.
#include <QGraphicsPathItem>
#include <QGraphicsScene>
#include <QGraphicsView>
#include <QStringList>

#include <map>
#include <string>

#include "nodes/graph.h"

namespace envy::gui {

class Document;
class EdgeItem;

/// One node: a box with its id and type, input ports on the left, outputs on the right.
class NodeItem : public QGraphicsItem {
public:
    static constexpr double kWidth = 150, kHeader = 36, kPortStep = 16, kPortRadius = 5;

    NodeItem(const nodes::Node& node);
    const std::string& id() const { return id_; }
    const nodes::NodeType& nodeType() const { return *type_; }
    /// Scene position of an input's (or output's) dot; the node's top-left if there is none.
    QPointF inputPos(const std::string& port) const;
    QPointF outputPos(const std::string& port) const;
    /// The output (resp. input) whose dot is within reach of scene point \p p, or "".
    std::string outputAt(QPointF p) const;
    std::string inputAt(QPointF p) const;

    void setFailed(bool failed);
    bool failed() const { return failed_; }
    /// The node's warnings of the shown evaluation: a badge "⚠ N" in its header, the
    /// messages as its tool tip; empty clears.
    void setWarnings(const QStringList& warnings);
    const QStringList& warnings() const { return warnings_; }
    void setViewed(bool viewed);

    QRectF boundingRect() const override;
    void paint(QPainter* p, const QStyleOptionGraphicsItem* option, QWidget* widget) override;

protected:
    QVariant itemChange(GraphicsItemChange change, const QVariant& value) override;

private:
    std::string id_;
    const nodes::NodeType* type_;
    bool failed_ = false, viewed_ = false;
    QStringList warnings_;
};

/// One connection, a cubic curve from an output dot to an input dot.
class EdgeItem : public QGraphicsPathItem {
public:
    explicit EdgeItem(nodes::Connection c);
    const nodes::Connection& connection() const { return c_; }
    /// Redraws between the two ports' current dots.
    void track(const NodeItem* from, const NodeItem* to);

private:
    nodes::Connection c_;
};

class GraphScene : public QGraphicsScene, public nodes::GraphObserver {
    Q_OBJECT
public:
    explicit GraphScene(Document& doc, QObject* parent = nullptr);
    ~GraphScene() override;

    NodeItem* nodeItem(const std::string& id) const;
    size_t nodeCount() const { return nodes_.size(); }
    size_t edgeCount() const { return edges_.size(); }
    const std::map<nodes::Endpoint, EdgeItem*>& edges() const { return edges_; }

    /// Marks the node that failed (red), clearing the previous mark; "" clears.
    void setFailedNode(const std::string& id);
    /// Sets every node's warnings (NodeItem::setWarnings); nodes not in \p byNode have none.
    void setWarnings(const std::map<std::string, QStringList>& byNode);
    /// Redraws the curves at node \p id (while it is dragged).
    void nodeItemMoved(const std::string& id);
    /// Connects \p from to \p to through the Graph; a refusal goes to message().
    bool connectPorts(const nodes::Endpoint& from, const nodes::Endpoint& to);
    /// Adds a node of \p typeId at \p pos and selects it; returns its id ("" if refused).
    std::string addNodeAt(const std::string& typeId, QPointF pos);
    /// Removes the selected node (Delete).
    void removeSelected();

signals:
    /// A refusal or a notice for the status bar.
    void message(const QString& text);

protected:
    void mousePressEvent(QGraphicsSceneMouseEvent* e) override;
    void mouseMoveEvent(QGraphicsSceneMouseEvent* e) override;
    void mouseReleaseEvent(QGraphicsSceneMouseEvent* e) override;
    void keyPressEvent(QKeyEvent* e) override;
    void contextMenuEvent(QGraphicsSceneContextMenuEvent* e) override;

private:
    void nodeAdded(const nodes::Graph&, const std::string& id) override;
    void nodeRemoved(const nodes::Graph&, const std::string& id) override;
    void nodeMoved(const nodes::Graph&, const std::string& id) override;
    void connectionAdded(const nodes::Graph&, const nodes::Connection& c) override;
    void connectionRemoved(const nodes::Graph&, const nodes::Connection& c) override;
    void graphReset(const nodes::Graph&) override;
    void rebuild();
    void addEdge(const nodes::Connection& c);
    NodeItem* nodeItemAt(QPointF p) const;
    void syncSelectionFromDocument();
    void syncSelectionToDocument();

    Document& doc_;
    std::map<std::string, NodeItem*> nodes_;
    std::map<nodes::Endpoint, EdgeItem*> edges_;  ///< by the input they feed
    std::string failed_;
    bool syncing_ = false;
    // A connection being dragged out of an output port.
    nodes::Endpoint dragFrom_;
    QGraphicsPathItem* dragLine_ = nullptr;
};

/// The view: pans with the middle button or scroll bars, zooms with the wheel.
class GraphView : public QGraphicsView {
public:
    explicit GraphView(GraphScene* scene, QWidget* parent = nullptr);

protected:
    void wheelEvent(QWheelEvent* e) override;
};

}  // namespace envy::gui
