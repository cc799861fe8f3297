#include "nodes/graph.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <set>
#include <tuple>

#include "core/util/error.h"

namespace envy::nodes {

std::string nodeWhere(std::string_view id) { return "node '" + std::string(id) + "'"; }

const Param& Node::param(std::string_view name) const {
    const int i = type->paramIndex(name);
    if (i < 0) throw Error(nodeWhere(id), type->id + " has no parameter '" + std::string(name) + "'");
    return params[size_t(i)];
}

const Node* GraphData::findNode(std::string_view id) const {
    auto it = nodes.find(id);
    return it == nodes.end() ? nullptr : it->second.get();
}

const Endpoint* GraphData::sourceOf(const Endpoint& to) const {
    auto it = inputs.find(to);
    return it == inputs.end() ? nullptr : &it->second;
}

std::vector<Connection> GraphData::connections() const {
    std::vector<Connection> out;
    for (const auto& [to, from] : inputs) out.push_back({from, to});
    return out;
}

namespace {

/// Node id → ids of the nodes its outputs feed.
std::map<std::string, std::set<std::string>> consumers(const GraphData& g) {
    std::map<std::string, std::set<std::string>> out;
    for (const auto& [to, from] : g.inputs) out[from.node].insert(to.node);
    return out;
}

/// A path of node ids from \p start to \p goal along connections, or empty.
std::vector<std::string> pathBetween(const std::map<std::string, std::set<std::string>>& next, const std::string& start,
                                     const std::string& goal) {
    std::map<std::string, std::string> parent;
    std::vector<std::string> stack{start};
    parent[start] = "";
    while (!stack.empty()) {
        std::string n = stack.back();
        stack.pop_back();
        if (n == goal) {
            std::vector<std::string> path;
            for (std::string c = goal; !c.empty(); c = parent[c]) path.push_back(c);
            std::reverse(path.begin(), path.end());
            return path;
        }
        auto it = next.find(n);
        if (it == next.end()) continue;
        for (const std::string& m : it->second)
            if (!parent.count(m)) {
                parent[m] = n;
                stack.push_back(m);
            }
    }
    return {};
}

std::string joinPath(const std::vector<std::string>& ids) {
    std::string s;
    for (const std::string& id : ids) s += (s.empty() ? "'" : " → '") + id + "'";
    return s;
}

}  // namespace

std::vector<std::string> GraphData::downstreamOf(std::string_view id) const {
    const auto next = consumers(*this);
    std::set<std::string> seen{std::string(id)};
    std::vector<std::string> stack{std::string(id)};
    while (!stack.empty()) {
        std::string n = stack.back();
        stack.pop_back();
        auto it = next.find(n);
        if (it == next.end()) continue;
        for (const std::string& m : it->second)
            if (seen.insert(m).second) stack.push_back(m);
    }
    return {seen.begin(), seen.end()};
}

std::vector<std::string> GraphData::dataFlowOrder() const {
    std::map<std::string, size_t> pending;                 // connected inputs not yet placed
    std::map<std::string, std::vector<std::string>> feeds;  // one entry per connection
    for (const auto& [id, n] : nodes) pending[id] = 0;
    for (const auto& [to, from] : inputs) {
        ++pending[to.node];
        feeds[from.node].push_back(to.node);
    }
    std::set<std::tuple<double, std::string>> ready;
    auto markReady = [&](const std::string& id) { ready.emplace(nodes.find(id)->second->position.x, id); };
    for (const auto& [id, count] : pending)
        if (count == 0) markReady(id);
    std::vector<std::string> order;
    while (!ready.empty()) {
        const std::string id = std::get<1>(*ready.begin());
        ready.erase(ready.begin());
        order.push_back(id);
        for (const std::string& m : feeds[id])
            if (--pending[m] == 0) markReady(m);
    }
    if (order.size() < nodes.size()) {
        const std::set<std::string> placed(order.begin(), order.end());
        for (const auto& [id, n] : nodes)
            if (!placed.count(id)) order.push_back(id);
    }
    return order;
}

std::vector<std::string> GraphData::findCycle() const {
    const auto next = consumers(*this);
    // Iterative DFS with colours; the grey stack is the current path.
    std::map<std::string, int> colour;  // 0 white, 1 grey, 2 black
    for (const auto& [start, n] : nodes) {
        if (colour[start]) continue;
        std::vector<std::pair<std::string, std::vector<std::string>>> stack;
        auto children = [&](const std::string& id) {
            auto it = next.find(id);
            return it == next.end() ? std::vector<std::string>() : std::vector<std::string>(it->second.rbegin(), it->second.rend());
        };
        stack.push_back({start, children(start)});
        colour[start] = 1;
        while (!stack.empty()) {
            auto& [id, todo] = stack.back();
            if (todo.empty()) {
                colour[id] = 2;
                stack.pop_back();
                continue;
            }
            std::string m = todo.back();
            todo.pop_back();
            if (colour[m] == 1) {
                std::vector<std::string> cycle;
                bool on = false;
                for (const auto& [sid, t] : stack) {
                    if (sid == m) on = true;
                    if (on) cycle.push_back(sid);
                }
                cycle.push_back(m);
                return cycle;
            }
            if (colour[m] == 0) {
                colour[m] = 1;
                stack.push_back({m, children(m)});
            }
        }
    }
    return {};
}

std::string checkConnection(const GraphData& g, const Endpoint& from, const Endpoint& to) {
    const Node* a = g.findNode(from.node);
    if (!a) return "no node '" + from.node + "' (connection from '" + from.str() + "')";
    const Node* b = g.findNode(to.node);
    if (!b) return "no node '" + to.node + "' (connection to '" + to.str() + "')";
    const int out = a->type->outputIndex(from.port);
    if (out < 0) {
        std::vector<std::string> names;
        for (const PortSpec& p : a->type->outputs) names.push_back(p.name);
        return "node '" + from.node + "' (" + a->type->id + ") has no output '" + from.port + "'" + didYouMean(from.port, names);
    }
    const int in = b->type->inputIndex(to.port);
    if (in < 0) {
        std::vector<std::string> names;
        for (const PortSpec& p : b->type->inputs) names.push_back(p.name);
        return "node '" + to.node + "' (" + b->type->id + ") has no input '" + to.port + "'" + didYouMean(to.port, names);
    }
    const PortType ta = a->type->outputs[size_t(out)].type, tb = b->type->inputs[size_t(in)].type;
    if (ta != tb)
        return "type mismatch: '" + from.str() + "' carries " + std::string(portTypeName(ta)) + " but '" + to.str() + "' takes " +
               std::string(portTypeName(tb));
    if (const Endpoint* src = g.sourceOf(to))
        return "input '" + to.str() + "' is already connected (from '" + src->str() + "')";
    if (from.node == to.node) return "connecting '" + from.str() + "' to '" + to.str() + "' would connect a node to itself";
    auto path = pathBetween(consumers(g), to.node, from.node);
    if (!path.empty()) {
        path.push_back(to.node);
        return "connecting '" + from.str() + "' to '" + to.str() + "' would close a cycle: " + joinPath(path);
    }
    return "";
}

Graph::Graph(const NodeRegistry& reg) : reg_(&reg) {}
Graph::Graph(const NodeRegistry& reg, GraphData data) : reg_(&reg), data_(std::move(data)) {}

template <class F>
void Graph::notify(F&& f) {
    ++revision_;
    const std::vector<GraphObserver*> obs = observers_;  // a callback may remove itself
    for (GraphObserver* o : obs) f(*o);
}

void Graph::addObserver(GraphObserver* o) {
    if (std::find(observers_.begin(), observers_.end(), o) == observers_.end()) observers_.push_back(o);
}
void Graph::removeObserver(GraphObserver* o) { observers_.erase(std::remove(observers_.begin(), observers_.end(), o), observers_.end()); }

const Node& Graph::nodeOrThrow(std::string_view id) const {
    const Node* n = data_.findNode(id);
    if (!n) throw Error(nodeWhere(id), "no such node");
    return *n;
}

std::shared_ptr<Node> Graph::edit(std::string_view id) const { return std::make_shared<Node>(nodeOrThrow(id)); }

void Graph::commit(std::shared_ptr<Node> n) {
    std::string id = n->id;
    data_.nodes[id] = std::move(n);
}

std::string Graph::addNode(std::string_view typeId, std::string id, glm::dvec2 position) {
    const NodeType* t = reg_->find(typeId);
    if (!t) throw Error("unknown node type '" + std::string(typeId) + "'" + didYouMean(typeId, reg_->ids()));
    if (id.empty()) {
        std::string stem;
        for (char c : t->displayName)
            if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') stem += char(std::tolower(static_cast<unsigned char>(c)));
        if (stem.empty() || !isIdentifier(stem)) stem = "node";
        for (int n = 1; id.empty() || data_.findNode(id); ++n) id = stem + std::to_string(n);
    }
    if (!isIdentifier(id)) throw Error(nodeWhere(id), "a node id is a letter or '_' followed by letters, digits or '_'");
    if (data_.findNode(id)) throw Error(nodeWhere(id), "a node with this id exists");
    auto n = std::make_shared<Node>();
    n->id = id;
    n->type = t;
    n->position = position;
    for (const ParamSpec& p : t->params) n->params.emplace_back(p.defaultValue);
    commit(std::move(n));
    notify([&](GraphObserver& o) { o.nodeAdded(*this, id); });
    return id;
}

void Graph::removeNode(std::string_view idView) {
    const std::string id(idView);
    nodeOrThrow(id);
    for (const Connection& c : data_.connections())
        if (c.from.node == id || c.to.node == id) {
            data_.inputs.erase(c.to);
            notify([&](GraphObserver& o) { o.connectionRemoved(*this, c); });
        }
    data_.nodes.erase(data_.nodes.find(id));
    notify([&](GraphObserver& o) { o.nodeRemoved(*this, id); });
}

namespace {
const ParamSpec& specOrThrow(const Node& n, std::string_view param) {
    const ParamSpec* s = n.type->findParam(param);
    if (!s) {
        std::vector<std::string> names;
        for (const ParamSpec& p : n.type->params) names.push_back(p.name);
        throw Error(nodeWhere(n.id), n.type->id + " has no parameter '" + std::string(param) + "'" + didYouMean(param, names));
    }
    return *s;
}

void checkValue(const Node& n, const ParamSpec& s, const ParamValue& v) {
    const std::string why = checkParamValue(s, v);
    if (!why.empty()) throw Error(nodeWhere(n.id), "parameter '" + s.name + "': " + why);
}

void checkKey(const Node& n, const ParamSpec& s, const Keyframe& k) {
    if (!s.keyframeable())
        throw Error(nodeWhere(n.id), "parameter '" + s.name + "' (" + std::string(paramTypeName(s.type)) + ") cannot be keyframed");
    checkValue(n, s, k.value);
    const std::string why = checkInterp(s, k.interp);
    if (!why.empty()) throw Error(nodeWhere(n.id), "parameter '" + s.name + "': " + why);
}
}  // namespace

void Graph::setParam(std::string_view node, std::string_view param, ParamValue value) {
    setParam(node, param, Param(std::move(value)));
}

void Graph::setParam(std::string_view node, std::string_view param, Param p) {
    auto n = edit(node);
    const ParamSpec& s = specOrThrow(*n, param);
    if (p.isAnimated())
        for (const Keyframe& k : p.keys()) checkKey(*n, s, k);
    else
        checkValue(*n, s, p.constant());
    Param& slot = n->params[size_t(n->type->paramIndex(param))];
    if (slot == p) return;
    slot = std::move(p);
    commit(n);
    notify([&](GraphObserver& o) { o.paramChanged(*this, n->id, s.name); });
}

void Graph::setKey(std::string_view node, std::string_view param, Keyframe key) {
    auto n = edit(node);
    const ParamSpec& s = specOrThrow(*n, param);
    checkKey(*n, s, key);
    n->params[size_t(n->type->paramIndex(param))].setKey(std::move(key));
    commit(n);
    notify([&](GraphObserver& o) { o.paramChanged(*this, n->id, s.name); });
}

bool Graph::removeKey(std::string_view node, std::string_view param, int frame) {
    auto n = edit(node);
    const ParamSpec& s = specOrThrow(*n, param);
    if (!n->params[size_t(n->type->paramIndex(param))].removeKey(frame)) return false;
    commit(n);
    notify([&](GraphObserver& o) { o.paramChanged(*this, n->id, s.name); });
    return true;
}

void Graph::connect(const Endpoint& from, const Endpoint& to) {
    const std::string why = checkConnection(data_, from, to);
    if (!why.empty()) throw Error(nodeWhere(to.node), why);
    data_.inputs[to] = from;
    const Connection c{from, to};
    notify([&](GraphObserver& o) { o.connectionAdded(*this, c); });
}

bool Graph::disconnect(const Endpoint& to) {
    auto it = data_.inputs.find(to);
    if (it == data_.inputs.end()) return false;
    const Connection c{it->second, to};
    data_.inputs.erase(it);
    notify([&](GraphObserver& o) { o.connectionRemoved(*this, c); });
    return true;
}

void Graph::setPosition(std::string_view node, glm::dvec2 position) {
    auto n = edit(node);
    if (n->position == position) return;
    n->position = position;
    commit(n);
    notify([&](GraphObserver& o) { o.nodeMoved(*this, n->id); });
}

void Graph::setFrameRange(FrameRange r) {
    if (r.end < r.start)
        throw Error("frame range", "ends (" + std::to_string(r.end) + ") before it starts (" + std::to_string(r.start) + ")");
    if (r == data_.frames) return;
    data_.frames = r;
    notify([&](GraphObserver& o) { o.frameRangeChanged(*this); });
}

void Graph::reset(GraphData data) {
    data_ = std::move(data);
    notify([&](GraphObserver& o) { o.graphReset(*this); });
}

}  // namespace envy::nodes
