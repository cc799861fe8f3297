#pragma once
/// \file What the GUI edits: one Graph, the file it came from, the current frame, the selected
/// node and the node the viewer shows. The Graph stays the model (its observers hear of every
/// mutation); the Document only adds what a window needs around it and says so with signals.
#include <QObject>

#include <string>
#include <utility>

#include "nodes/graph.h"
#include "nodes/undo_history.h"
#include "nodes/viewer_state.h"

namespace envy::gui {

class Document : public QObject, public nodes::GraphObserver {
    Q_OBJECT
public:
    explicit Document(QObject* parent = nullptr);
    ~Document() override;

    nodes::Graph& graph() { return graph_; }
    const nodes::Graph& graph() const { return graph_; }

    /// The file the graph was loaded from or last saved to ("" for a new graph).
    const std::string& path() const { return path_; }
    /// Whether the graph changed since it was loaded, saved or made new.
    bool modified() const { return graph_.revision() != savedRevision_; }

    /// An empty graph, relative paths resolving against the working directory.
    void newGraph();
    /// Loads \p path; throws envy::Error (GraphFileError: every problem with file:line:col and
    /// node id) and leaves the current graph as it was.
    void open(const std::string& path);
    /// Undo and redo (nodes/undo_history.h): each closed step is one user action. The window
    /// closes a step once per turn of its event loop. Frame and selection stay where they
    /// are (the selection is dropped if its node is gone).
    bool undo();
    bool redo();
    void closeUndoStep() { history_.closeStep(); }
    bool canUndo() const { return history_.canUndo(); }
    bool canRedo() const { return history_.canRedo(); }
    /// Saves to \p path (atomic); throws envy::Error on failure.
    void save(const std::string& path);

    int frame() const { return frame_; }
    /// Clamped to the graph's frame range.
    void setFrame(int frame);

    const std::string& selected() const { return selected_; }
    void select(const std::string& id);

    /// The node the viewer falls back to: the one set with setViewed() while it exists, else
    /// the node named "render", else the first Render node by id; "" if none.
    std::string viewed() const;
    void setViewed(const std::string& id);

    /// The node and output the viewer shows: the selected node's first Image output; for a
    /// selected node that takes strokes, the Render its strokes are painted on
    /// (nodes::strokeCanvasOf); else the viewed node's first Image output, else its first
    /// output (a map view of an EnvMap or Layers); empty strings if no node is viewed.
    std::pair<std::string, std::string> shownOutput() const;

    /// The viewer's settings, saved with the graph (its `viewer` block) and read back by
    /// open() when the file has one. Setting them does not mark the graph modified.
    const nodes::ViewerState& viewerState() const { return viewerState_; }
    void setViewerState(const nodes::ViewerState& s) { viewerState_ = s; }

signals:
    /// Any mutation of the graph (after it is made).
    void graphChanged();
    /// The set of nodes changed (added, removed, or the graph replaced).
    void nodesChanged();
    /// The path or the modified mark changed.
    void fileStateChanged();
    void frameChanged(int frame);
    void framesChanged();
    void selectionChanged();
    void viewedChanged();
    /// open() read a file with a `viewer` block into viewerState().
    void viewerStateLoaded();

private:
    void nodeAdded(const nodes::Graph&, const std::string&) override;
    void nodeRemoved(const nodes::Graph&, const std::string& id) override;
    void paramChanged(const nodes::Graph&, const std::string&, const std::string&) override { touched(); }
    void nodeMoved(const nodes::Graph&, const std::string&) override { touched(); }
    void connectionAdded(const nodes::Graph&, const nodes::Connection&) override { touched(); }
    void connectionRemoved(const nodes::Graph&, const nodes::Connection&) override { touched(); }
    void frameRangeChanged(const nodes::Graph&) override;
    void graphReset(const nodes::Graph&) override;
    void touched();
    /// After the content was replaced: back to the first frame, nothing selected.
    void resetState();

    nodes::Graph graph_;
    nodes::UndoHistory history_{graph_};  // after graph_: it watches it
    bool restoring_ = false;              // an undo or redo is replacing the content
    std::string path_;
    uint64_t savedRevision_ = 0;
    int frame_ = 1;
    std::string selected_;
    std::string viewed_;
    nodes::ViewerState viewerState_;
};

}  // namespace envy::gui
