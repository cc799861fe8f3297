#pragma once
/// \file Undo and redo for a Graph, without Qt: the editor's history of whole-graph
/// snapshots (cheap: nodes are shared and copied on write, nodes/graph.h).
///
/// The history watches the graph. Every change made between two closeStep() calls is one
/// step, so a user action that makes several mutations (removing a node removes its
/// connections first) undoes at once; the GUI closes a step once per turn of its event
/// loop. A change after an undo drops the redo steps. Replacing the whole content from
/// outside (loading a file, Graph::reset) starts a new history.
#include <cstddef>
#include <memory>
#include <vector>

#include "nodes/graph.h"

namespace envy::nodes {

class UndoHistory final : public GraphObserver {
public:
    /// Watches \p graph, which must outlive the history; keeps at most \p limit steps.
    explicit UndoHistory(Graph& graph, size_t limit = 200);
    ~UndoHistory() override;
    UndoHistory(const UndoHistory&) = delete;
    UndoHistory& operator=(const UndoHistory&) = delete;

    /// Ends the step the changes since the last call make (nothing if there were none).
    void closeStep();
    bool canUndo() const;
    bool canRedo() const { return !redo_.empty(); }
    /// Puts the graph back as it was before the last step (closing an open one first);
    /// false if there is none.
    bool undo();
    /// Re-applies the last undone step; false if there is none.
    bool redo();
    size_t undoCount() const { return undo_.size() + (dirty_ ? 1 : 0); }
    size_t redoCount() const { return redo_.size(); }

private:
    void changed();
    void restore(std::shared_ptr<const GraphData> data);

    void nodeAdded(const Graph&, const std::string&) override { changed(); }
    void nodeRemoved(const Graph&, const std::string&) override { changed(); }
    void paramChanged(const Graph&, const std::string&, const std::string&) override { changed(); }
    void nodeMoved(const Graph&, const std::string&) override { changed(); }
    void connectionAdded(const Graph&, const Connection&) override { changed(); }
    void connectionRemoved(const Graph&, const Connection&) override { changed(); }
    void frameRangeChanged(const Graph&) override { changed(); }
    void graphReset(const Graph&) override;

    Graph& graph_;
    size_t limit_;
    std::shared_ptr<const GraphData> current_;  ///< the graph as of the last closed step
    std::vector<std::shared_ptr<const GraphData>> undo_, redo_;
    bool dirty_ = false;     ///< changes since current_
    bool applying_ = false;  ///< an undo or redo is replacing the content
};

}  // namespace envy::nodes
