// Stage 4 of loading (build), the whole load, and saving with a deterministic layout.
#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/image/atomic_write.h"
#include "core/scene/json_check.h"
#include "nodes/graph_file.h"
#include "nodes/param_json.h"
#include "nodes/paths.h"

namespace envy::nodes {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {
GraphDiagnostic firstOf(const std::vector<GraphDiagnostic>& d) {
    return d.empty() ? GraphDiagnostic{"", "invalid graph"} : d.front();
}
}  // namespace

GraphFileError::GraphFileError(std::vector<GraphDiagnostic> diagnostics)
    : Error(firstOf(diagnostics).where, firstOf(diagnostics).what), diagnostics_(std::move(diagnostics)) {
    for (const GraphDiagnostic& d : diagnostics_) all_ += (all_.empty() ? "" : "\n") + d.where + ": " + d.what;
    if (diagnostics_.empty()) all_ = "invalid graph";
}

GraphData buildGraph(const json& doc, const NodeRegistry& reg, const std::string& baseDir) {
    GraphData g;
    g.baseDir = baseDir;
    if (doc.contains("frames")) g.frames = {doc["frames"]["start"].get<int>(), doc["frames"]["end"].get<int>()};
    if (doc.contains("viewer")) g.viewer = viewerStateFromJson(doc["viewer"]);
    std::string why;
    for (const json& nj : doc["nodes"]) {
        auto n = std::make_shared<Node>();
        n->id = nj["id"].get<std::string>();
        n->type = &reg.get(nj["type"].get<std::string>());
        if (nj.contains("position")) n->position = {nj["position"][0].get<double>(), nj["position"][1].get<double>()};
        for (const ParamSpec& s : n->type->params) {
            if (nj.contains("keys") && nj["keys"].contains(s.name)) {
                std::vector<Keyframe> keys;
                for (const json& k : nj["keys"][s.name]) {
                    Keyframe key;
                    key.frame = k["frame"].get<int>();
                    key.value = *paramFromJson(s, k["value"], &why);
                    key.interp = s.type == ParamType::Strokes ? Interp::Step : Interp::Linear;
                    if (k.contains("interp")) key.interp = *parseInterp(k["interp"].get<std::string>());
                    keys.push_back(std::move(key));
                }
                n->params.push_back(Param::animated(std::move(keys)));
            } else if (nj.contains("params") && nj["params"].contains(s.name)) {
                n->params.emplace_back(*paramFromJson(s, nj["params"][s.name], &why));
            } else {
                n->params.emplace_back(s.defaultValue);
            }
        }
        std::string id = n->id;
        g.nodes.emplace(std::move(id), std::move(n));
    }
    if (doc.contains("connections"))
        for (const json& c : doc["connections"]) {
            auto split = [](const std::string& s) {
                const size_t dot = s.find('.');
                return Endpoint{s.substr(0, dot), s.substr(dot + 1)};
            };
            g.inputs.emplace(split(c["to"].get<std::string>()), split(c["from"].get<std::string>()));
        }
    return g;
}

void locateDiagnostics(std::vector<GraphDiagnostic>& problems, const std::string& text, const std::string& source) {
    const std::string prefix = source + ": /";
    for (GraphDiagnostic& d : problems) {
        if (!d.where.starts_with(prefix)) continue;
        const std::string pointer = d.where.substr(source.size() + 2);
        if (const auto at = jsonPointerOffset(text, pointer == "/" ? "" : pointer))
            d.where = lineColumnOf(source, text, *at) + ": " + pointer;
    }
}

GraphData parseGraph(const std::string& text, const std::string& source, const std::string& baseDir, const NodeRegistry& reg) {
    json doc = parseGraphText(text, source);
    const int version = upgradeGraphJson(doc, source);
    std::vector<GraphDiagnostic> problems = validateGraphJson(doc, source, reg);
    if (!problems.empty()) {
        if (upgradeKeepsPointers(version)) locateDiagnostics(problems, text, source);
        throw GraphFileError(std::move(problems));
    }
    return buildGraph(doc, reg, baseDir);
}

GraphData loadGraph(const std::string& path, const NodeRegistry& reg) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open graph file");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw Error(path, "cannot read graph file");
    return parseGraph(ss.str(), path, folderOf(path), reg);
}

namespace {

ordered_json ordered(const json& j) {
    if (j.is_object()) {
        ordered_json o = ordered_json::object();
        for (auto it = j.begin(); it != j.end(); ++it) o[it.key()] = ordered(it.value());  // keys sorted
        return o;
    }
    if (j.is_array()) {
        ordered_json a = ordered_json::array();
        for (const json& e : j) a.push_back(ordered(e));
        return a;
    }
    switch (j.type()) {
        case json::value_t::boolean: return j.get<bool>();
        case json::value_t::number_integer: return j.get<int64_t>();
        case json::value_t::number_unsigned: return j.get<uint64_t>();
        case json::value_t::number_float: return j.get<double>();
        case json::value_t::string: return j.get<std::string>();
        default: return nullptr;
    }
}

std::string scalar(const ordered_json& j) { return j.dump(-1, ' ', false, ordered_json::error_handler_t::replace); }

/// One line: {"a": 1, "b": [1.0, 2.0]}.
std::string compact(const ordered_json& j) {
    if (j.is_object()) {
        std::string s = "{";
        for (auto it = j.begin(); it != j.end(); ++it)
            s += (it == j.begin() ? "" : ", ") + scalar(ordered_json(it.key())) + ": " + compact(it.value());
        return s + "}";
    }
    if (j.is_array()) {
        std::string s = "[";
        for (size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + compact(j[i]);
        return s + "]";
    }
    return scalar(j);
}

int depth(const ordered_json& j) {
    int d = 0;
    if (j.is_structured())
        for (const auto& e : j) d = std::max(d, depth(e));
    return j.is_structured() ? d + 1 : 0;
}

/// Pretty-prints with two-space indents, keeping short, shallow values on one line, so keys,
/// colours and connections read as they would be typed. A pure function of the content.
/// \p force levels are always expanded: the root, each node, each connection list.
void print(const ordered_json& j, int indent, std::string& out, int force) {
    const std::string one = compact(j);
    if (!j.is_structured() || j.empty() || (force <= 0 && depth(j) <= 4 && one.size() + size_t(indent) <= 100)) {
        out += one;
        return;
    }
    const std::string pad(size_t(indent + 2), ' ');
    out += j.is_object() ? "{\n" : "[\n";
    size_t i = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++i) {
        out += pad;
        int childForce = force - 1;
        if (j.is_object()) {
            out += scalar(ordered_json(it.key())) + ": ";
            if (indent == 0) childForce = it.key() == "nodes" ? 2 : it.key() == "connections" ? 1 : 0;
        }
        print(it.value(), indent + 2, out, childForce);
        out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += std::string(size_t(indent), ' ') + (j.is_object() ? "}" : "]");
}

/// Node ids in data-flow order (Kahn's algorithm, ready nodes by id): sources first, so a
/// file reads the way the graph runs, and the order is still a function of the content.
std::vector<std::string> flowOrder(const GraphData& g) {
    std::map<std::string, int> waiting;
    std::map<std::string, std::vector<std::string>> next;
    for (const auto& [id, n] : g.nodes) waiting[id] = 0;
    for (const auto& [to, from] : g.inputs) {
        ++waiting[to.node];
        next[from.node].push_back(to.node);
    }
    std::set<std::string> ready;
    for (const auto& [id, w] : waiting)
        if (w == 0) ready.insert(id);
    std::vector<std::string> order;
    while (!ready.empty()) {
        const std::string id = *ready.begin();
        ready.erase(ready.begin());
        order.push_back(id);
        for (const std::string& m : next[id])
            if (--waiting[m] == 0) ready.insert(m);
    }
    for (const auto& [id, w] : waiting)  // only for a cyclic graph, which validation refuses
        if (w > 0) order.push_back(id);
    return order;
}

}  // namespace

std::string graphToText(const GraphData& g, const std::string& fileDir) {
    ordered_json doc;
    doc["format"] = kGraphFormat;
    doc["version"] = kGraphVersion;
    doc["frames"] = {{"start", g.frames.start}, {"end", g.frames.end}};
    ordered_json nodes = ordered_json::array();
    const std::vector<std::string> order = flowOrder(g);
    std::map<std::string, size_t> rank;
    for (const std::string& id : order) {
        rank[id] = rank.size();
        const std::shared_ptr<const Node>& n = g.nodes.find(id)->second;
        ordered_json nj;
        nj["id"] = id;
        nj["type"] = n->type->id;
        nj["position"] = {n->position.x, n->position.y};
        ordered_json params = ordered_json::object(), keys = ordered_json::object();
        for (size_t i = 0; i < n->type->params.size(); ++i) {
            const ParamSpec& s = n->type->params[i];
            const Param& p = n->params[i];
            if (p.isAnimated()) {
                ordered_json list = ordered_json::array();
                for (const Keyframe& k : p.keys())
                    list.push_back({{"frame", k.frame}, {"value", ordered(paramToJson(s, k.value))}, {"interp", interpName(k.interp)}});
                keys[s.name] = list;
                continue;
            }
            if (p.constant() == s.defaultValue) continue;
            ParamValue v = p.constant();
            if (s.type == ParamType::Path) v = pathForSave(g.baseDir, fileDir, std::get<std::string>(v));
            params[s.name] = ordered(paramToJson(s, v));
        }
        if (!params.empty()) nj["params"] = params;
        if (!keys.empty()) nj["keys"] = keys;
        nodes.push_back(nj);
    }
    doc["nodes"] = nodes;
    // Connections in the order of the inputs they feed: by node, then by port declaration.
    std::vector<Connection> cs = g.connections();
    auto place = [&](const Endpoint& to) {
        return std::make_pair(rank.at(to.node), g.findNode(to.node)->type->inputIndex(to.port));
    };
    std::sort(cs.begin(), cs.end(), [&](const Connection& a, const Connection& b) { return place(a.to) < place(b.to); });
    ordered_json connections = ordered_json::array();
    for (const Connection& c : cs) connections.push_back({{"from", c.from.str()}, {"to", c.to.str()}});
    doc["connections"] = connections;
    if (g.viewer) doc["viewer"] = ordered(viewerStateToJson(*g.viewer));
    std::string out;
    print(doc, 0, out, 1);
    return out + "\n";
}

void saveGraph(const GraphData& g, const std::string& path) {
    const std::string text = graphToText(g, folderOf(path));
    writeFileAtomically(path, [&](const std::string& temp) {
        std::ofstream f(temp, std::ios::binary | std::ios::trunc);
        f << text;
        f.close();
        if (!f) throw Error(path, "cannot write graph file");
    });
}

}  // namespace envy::nodes
