#pragma once
/// \file The graph model: nodes, their parameters, connections, and observers.
///
/// GraphData is the plain content (what is evaluated and saved); Graph is the model that owns
/// one, checks every mutation (types, ranges, port types, cycles) and tells observers about
/// it, so a GUI can watch the graph without owning evaluation (QtNodes' AbstractGraphModel).
/// Nodes are shared, immutable and copied on write, so snapshot() is cheap and a snapshot can
/// be evaluated on a worker thread while the GUI thread goes on editing the model.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nodes/param.h"
#include "nodes/registry.h"
#include "nodes/viewer_state.h"

namespace envy::nodes {

/// One end of a connection: a node and one of its ports.
struct Endpoint {
    std::string node;
    std::string port;
    auto operator<=>(const Endpoint&) const = default;
    /// "node.port", as graph files write it.
    std::string str() const { return node + "." + port; }
};

/// An edge from an output port to an input port.
struct Connection {
    Endpoint from;  ///< an output
    Endpoint to;    ///< an input
    bool operator==(const Connection&) const = default;
};

/// A node: its type, one Param per declared parameter (declaration order), and its place in
/// the GUI's node editor.
struct Node {
    std::string id;
    const NodeType* type = nullptr;
    std::vector<Param> params;
    glm::dvec2 position{0.0};

    /// The parameter \p name; throws envy::Error if the type has none.
    const Param& param(std::string_view name) const;
};

/// The frames a graph renders, inclusive.
struct FrameRange {
    int start = 1;
    int end = 1;
    bool operator==(const FrameRange&) const = default;
};

/// The content of a graph.
struct GraphData {
    std::map<std::string, std::shared_ptr<const Node>, std::less<>> nodes;
    /// Each connected input and the output feeding it (an input takes one connection).
    std::map<Endpoint, Endpoint> inputs;
    FrameRange frames;
    /// Folder that relative paths in parameters are resolved against (the graph file's).
    std::string baseDir;
    /// The file's optional `viewer` block (how the GUI showed images when it was saved);
    /// never evaluated, written back only if present.
    std::optional<ViewerState> viewer;

    const Node* findNode(std::string_view id) const;
    /// The output feeding input \p to, or nullptr.
    const Endpoint* sourceOf(const Endpoint& to) const;
    /// All connections, sorted by destination.
    std::vector<Connection> connections() const;
    /// \p id and every node downstream of it: what a change to \p id makes stale.
    std::vector<std::string> downstreamOf(std::string_view id) const;
    /// A cycle as node ids (first repeated at the end), or empty if the graph is acyclic.
    std::vector<std::string> findCycle() const;
    /// Every node id, each after all the nodes that feed it; among nodes ready at the same
    /// time, left to right in the node editor (position x), then by id. Nodes on a cycle
    /// (which a validated graph has not) come last, by id.
    std::vector<std::string> dataFlowOrder() const;
};

class Graph;

/// Told about every change of a Graph, after it is made. Callbacks run on the mutating
/// thread and must not mutate the graph.
class GraphObserver {
public:
    virtual ~GraphObserver() = default;
    virtual void nodeAdded(const Graph&, const std::string& /*id*/) {}
    virtual void nodeRemoved(const Graph&, const std::string& /*id*/) {}
    virtual void paramChanged(const Graph&, const std::string& /*node*/, const std::string& /*param*/) {}
    virtual void nodeMoved(const Graph&, const std::string& /*id*/) {}
    virtual void connectionAdded(const Graph&, const Connection&) {}
    virtual void connectionRemoved(const Graph&, const Connection&) {}
    virtual void frameRangeChanged(const Graph&) {}
    /// The whole content was replaced (a file was loaded).
    virtual void graphReset(const Graph&) {}
};

/// The graph model. Not thread-safe: one thread (the GUI's) mutates it; evaluation runs on
/// snapshots. Every mutation that a user can get wrong throws envy::Error naming the node
/// ("node 'select1': …") and leaves the graph unchanged.
class Graph {
public:
    explicit Graph(const NodeRegistry& reg = builtinNodeRegistry());
    /// Takes \p data as it is (built by the graph-file loader, which validated it).
    Graph(const NodeRegistry& reg, GraphData data);

    const NodeRegistry& registry() const { return *reg_; }
    const GraphData& data() const { return data_; }
    /// A copy of the content that later mutations do not touch.
    std::shared_ptr<const GraphData> snapshot() const { return std::make_shared<const GraphData>(data_); }
    /// Counts mutations (0 for a fresh graph).
    uint64_t revision() const { return revision_; }

    /// Adds a node of type \p typeId with every parameter at its default; \p id empty picks
    /// "<displayname><n>" ("merge1"). Returns the id.
    std::string addNode(std::string_view typeId, std::string id = "", glm::dvec2 position = glm::dvec2(0.0));
    /// Removes the node and its connections (connectionRemoved is sent for each first).
    void removeNode(std::string_view id);

    /// Sets a parameter to a constant (dropping its keys).
    void setParam(std::string_view node, std::string_view param, ParamValue value);
    /// Sets a parameter to \p p (constant or animated), checking every key.
    void setParam(std::string_view node, std::string_view param, Param p);
    /// Adds or replaces the key on \p key.frame.
    void setKey(std::string_view node, std::string_view param, Keyframe key);
    /// Removes the key on \p frame; false if there was none.
    bool removeKey(std::string_view node, std::string_view param, int frame);

    /// Connects output \p from to input \p to. Throws if either is unknown, the port types
    /// differ, the input is already connected, or the edge would close a cycle.
    void connect(const Endpoint& from, const Endpoint& to);
    /// Disconnects input \p to; false if it was not connected.
    bool disconnect(const Endpoint& to);

    void setPosition(std::string_view node, glm::dvec2 position);
    void setFrameRange(FrameRange r);
    void setBaseDir(std::string dir) { data_.baseDir = std::move(dir); }
    /// Replaces the whole content (sends graphReset).
    void reset(GraphData data);

    void addObserver(GraphObserver* o);
    void removeObserver(GraphObserver* o);

private:
    const Node& nodeOrThrow(std::string_view id) const;
    /// A copy of node \p id to modify and store back with commit().
    std::shared_ptr<Node> edit(std::string_view id) const;
    void commit(std::shared_ptr<Node> n);
    template <class F>
    void notify(F&& f);

    const NodeRegistry* reg_;
    GraphData data_;
    uint64_t revision_ = 0;
    std::vector<GraphObserver*> observers_;
};

/// "" if input \p to may take output \p from in \p g (nodes and ports exist, types match,
/// input free, no cycle), else why not. Shared by Graph::connect and the file validator.
std::string checkConnection(const GraphData& g, const Endpoint& from, const Endpoint& to);

/// "node 'id'", the `where` of errors about a node.
std::string nodeWhere(std::string_view id);

}  // namespace envy::nodes
