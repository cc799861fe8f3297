#include "app/gui/document.h"

#include <QDir>

#include <algorithm>
#include <filesystem>

#include "nodes/graph_file.h"
#include "nodes/stroke_edit.h"

namespace envy::gui {

using namespace envy::nodes;

Document::Document(QObject* parent) : QObject(parent) {
    graph_.setBaseDir(QDir::currentPath().toStdString());
    graph_.addObserver(this);
}

Document::~Document() { graph_.removeObserver(this); }

void Document::newGraph() {
    GraphData empty;
    empty.baseDir = QDir::currentPath().toStdString();
    path_.clear();
    graph_.reset(std::move(empty));
    savedRevision_ = graph_.revision();
    emit fileStateChanged();
}

void Document::open(const std::string& path) {
    GraphData data = loadGraph(path, graph_.registry());  // throws before anything changes
    path_ = std::filesystem::absolute(path).lexically_normal().string();
    viewed_.clear();
    const std::optional<ViewerState> viewer = data.viewer;
    graph_.reset(std::move(data));
    savedRevision_ = graph_.revision();
    emit fileStateChanged();
    if (viewer) {  // a file without the block keeps the viewer as it is
        viewerState_ = *viewer;
        emit viewerStateLoaded();
    }
}

void Document::save(const std::string& path) {
    GraphData data = graph_.data();  // nodes are shared: a cheap copy
    data.viewer = viewerState_;
    saveGraph(data, path);
    path_ = std::filesystem::absolute(path).lexically_normal().string();
    savedRevision_ = graph_.revision();
    emit fileStateChanged();
}

void Document::setFrame(int frame) {
    const FrameRange r = graph_.data().frames;
    frame = std::clamp(frame, r.start, std::max(r.start, r.end));
    if (frame == frame_) return;
    frame_ = frame;
    emit frameChanged(frame_);
}

void Document::select(const std::string& id) {
    const std::string next = graph_.data().findNode(id) ? id : std::string();
    if (next == selected_) return;
    selected_ = next;
    emit selectionChanged();
}

std::string Document::viewed() const {
    const GraphData& g = graph_.data();
    if (!viewed_.empty() && g.findNode(viewed_)) return viewed_;
    if (g.findNode("render")) return "render";
    for (const auto& [id, node] : g.nodes)
        if (node->type->id == "envy.Render") return id;
    return {};
}

void Document::setViewed(const std::string& id) {
    if (!graph_.data().findNode(id) || id == viewed()) return;
    viewed_ = id;
    emit viewedChanged();
}

std::pair<std::string, std::string> Document::shownOutput() const {
    auto imageOutput = [&](const std::string& id) -> std::string {
        const Node* n = graph_.data().findNode(id);
        if (!n) return {};
        for (const PortSpec& p : n->type->outputs)
            if (p.type == PortType::Image) return p.name;
        return {};
    };
    if (std::string out = imageOutput(selected_); !out.empty()) return {selected_, out};
    const std::string v = viewed();
    if (const Node* n = graph_.data().findNode(selected_); n && takesStrokes(n->type->id)) {
        // Strokes are painted on the render the node feeds, whatever is viewed.
        const StrokeCanvas c = strokeCanvasOf(graph_.data(), selected_, v);
        if (!c.render.empty()) return {c.render, imageOutput(c.render)};
    }
    if (std::string out = imageOutput(v); !out.empty()) return {v, out};
    // With map views every output is viewable (an EnvMap, Layers): its first output.
    if (const Node* n = graph_.data().findNode(v); n && !n->type->outputs.empty()) return {v, n->type->outputs.front().name};
    return {};
}

void Document::touched() {
    emit graphChanged();
    emit fileStateChanged();
}

void Document::nodeAdded(const Graph&, const std::string&) {
    emit nodesChanged();
    touched();
}

void Document::nodeRemoved(const Graph&, const std::string& id) {
    if (id == selected_) {
        selected_.clear();
        emit selectionChanged();
    }
    emit nodesChanged();
    touched();
}

void Document::frameRangeChanged(const Graph&) {
    emit framesChanged();
    setFrame(frame_);
    touched();
}

bool Document::undo() {
    restoring_ = true;
    const bool done = history_.undo();
    restoring_ = false;
    return done;
}

bool Document::redo() {
    restoring_ = true;
    const bool done = history_.redo();
    restoring_ = false;
    return done;
}

void Document::graphReset(const Graph&) {
    if (restoring_) {
        // An undo or redo: the same document, so the frame and the selection stay.
        if (!selected_.empty() && !graph_.data().findNode(selected_)) select("");
        setFrame(frame_);  // clamped to a range the step may have changed
        emit nodesChanged();
        emit framesChanged();
        emit selectionChanged();
        touched();
        return;
    }
    resetState();
    emit nodesChanged();
    emit framesChanged();
    touched();
}

void Document::resetState() {
    frame_ = graph_.data().frames.start;
    selected_.clear();
    emit frameChanged(frame_);
    emit selectionChanged();
    emit viewedChanged();
}

}  // namespace envy::gui
