#pragma once
/// \file The node editor: a QGraphicsScene that observes the Graph (one item per node at its
/// position, port dots, one curve per connection) and turns gestures into Graph mutations —
/// dragging a node (setPosition on release), dragging from an output port to an input port
/// (connect), Delete (removeNode), the context menu's "Add node", Tab's search, copy / cut /
/// paste / duplicate (nodes/graph_clipboard.h). The scene never changes itself in answer to
/// a gesture: it mutates the Graph and follows what the observer says. The view navigates
/// (zoom about the cursor, middle-drag pan, F frames; nodes/graph_navigation.h).
#include <QGraphicsPathItem>
#include <QGraphicsScene>
#include <QGraphicsView>
#include <QStringList>

#include <map>
#include <string>
#include <vector>

#include "nodes/graph.h"

namespace envy::gui {

class Document;
class EdgeItem;
class NodeSearchPopup;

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
    /// Redraws between the two ports' current dots, routed around \p others (the scene's
    /// other nodes; nodes/graph_navigation.h routeWire).
    void track(const NodeItem* from, const NodeItem* to, const std::vector<const NodeItem*>& others = {}, double spread = 0);

private:
    nodes::Connection c_;
};

class GraphScene : public QGraphicsScene, public nodes::GraphObserver {
    Q_OBJECT
public:
    explicit GraphScene(Document& doc, QObject* parent = nullptr);
    ~GraphScene() override;

    NodeItem* nodeItem(const std::string& id) const;
    const nodes::NodeRegistry& registry() const;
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
    /// Adds a node of \p typeId at \p pos, connected after the selected node when a port of
    /// it fits (nodes/node_search.h connectionAfter); returns its id ("" if refused).
    std::string addNodeAfterSelection(const std::string& typeId, QPointF pos);
    /// Removes every selected node (Delete).
    void removeSelected();
    /// The selected nodes' ids, sorted.
    std::vector<std::string> selectedIds() const;
    /// Selects exactly \p ids (the Document's selection becomes the first).
    void selectOnly(const std::vector<std::string>& ids);

    /// Ctrl+C: the selection as graph-file text (nodes/graph_clipboard.h) on the system
    /// clipboard; false (and a message) when nothing is selected.
    bool copySelection();
    /// Ctrl+X: copy, then remove the selection (one undo step).
    bool cutSelection();
    /// Ctrl+V: adds the clipboard's fragment, moved by a step per paste of the same text so
    /// repeated pastes do not stack, and selects it. A clipboard that is not a graph
    /// fragment changes nothing and says why in message(). Returns the new ids.
    std::vector<std::string> paste();
    /// Ctrl+D / Alt+D: a copy of the selection beside it, without touching the clipboard.
    std::vector<std::string> duplicateSelection();
    /// Redraws every wire (after nodes moved: routes depend on all of them).
    void retrackAll();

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
    std::string lastPasted_;  ///< the clipboard text pasted last, and how often in a row
    int pasteCount_ = 0;
    // A connection being dragged out of an output port.
    nodes::Endpoint dragFrom_;
    QGraphicsPathItem* dragLine_ = nullptr;
};

/// The view: an unbounded canvas that zooms about the cursor (wheel), pans with the middle
/// button, frames the selection or everything (F), opens the node search (Tab) and holds
/// the editing shortcuts (Ctrl+C/X/V, Ctrl+D and Alt+D), which act only while the node
/// editor has the focus, so text fields keep their own copy and paste.
class GraphView : public QGraphicsView {
    Q_OBJECT
public:
    explicit GraphView(GraphScene* scene, QWidget* parent = nullptr);

    GraphScene* graphScene() const { return scene_; }
    /// The scale of the view (1: a scene unit is a pixel).
    double zoom() const { return transform().m11(); }
    /// Zooms to \p zoom keeping the scene point under viewport point \p anchor in place.
    void zoomAbout(double zoom, QPoint anchor);
    /// F: frames the selected nodes, or every node when none is selected.
    void frameSelection();
    void frameAll();
    /// Frames everything now and again on the next resizes until the user navigates (a
    /// file opened before the window has its final size is still framed).
    void frameAllSoon();
    /// Tab: the node search at viewport point \p at (the cursor, or the middle).
    void openSearch(QPoint at);
    NodeSearchPopup* searchPopup() const { return search_; }
    /// Copy, Cut, Paste, Duplicate: for the Edit menu; they act where the editor has focus.
    QList<QAction*> editActions() const { return editActions_; }

protected:
    bool event(QEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void resizeEvent(QResizeEvent* e) override;

private:
    void frameItems(const QList<QGraphicsItem*>& items);
    QPoint cursorOrCenter() const;

    GraphScene* scene_;
    NodeSearchPopup* search_ = nullptr;
    QList<QAction*> editActions_;
    bool panning_ = false, framePending_ = false;
    QPoint panLast_;
    QPointF searchAt_;  ///< where the node chosen in the search goes (the cursor at Tab)
};

}  // namespace envy::gui
