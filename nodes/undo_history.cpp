#include "nodes/undo_history.h"

namespace envy::nodes {

UndoHistory::UndoHistory(Graph& graph, size_t limit)
    : graph_(graph), limit_(limit < 1 ? 1 : limit), current_(graph.snapshot()) {
    graph_.addObserver(this);
}

UndoHistory::~UndoHistory() { graph_.removeObserver(this); }

void UndoHistory::changed() {
    if (!applying_) dirty_ = true;
}

void UndoHistory::graphReset(const Graph&) {
    if (applying_) return;
    // New content from outside (a file was opened): its history starts here.
    undo_.clear();
    redo_.clear();
    dirty_ = false;
    current_ = graph_.snapshot();
}

void UndoHistory::closeStep() {
    if (!dirty_) return;
    undo_.push_back(current_);
    if (undo_.size() > limit_) undo_.erase(undo_.begin());
    redo_.clear();
    current_ = graph_.snapshot();
    dirty_ = false;
}

bool UndoHistory::canUndo() const { return dirty_ || !undo_.empty(); }

void UndoHistory::restore(std::shared_ptr<const GraphData> data) {
    applying_ = true;
    try {
        graph_.reset(*data);
    } catch (...) {
        applying_ = false;
        throw;
    }
    applying_ = false;
    current_ = std::move(data);
}

bool UndoHistory::undo() {
    closeStep();
    if (undo_.empty()) return false;
    redo_.push_back(current_);
    auto before = undo_.back();
    undo_.pop_back();
    restore(std::move(before));
    return true;
}

bool UndoHistory::redo() {
    closeStep();  // a change made since the undo drops the redo steps (closeStep clears them)
    if (redo_.empty()) return false;
    undo_.push_back(current_);
    auto after = redo_.back();
    redo_.pop_back();
    restore(std::move(after));
    return true;
}

}  // namespace envy::nodes
