// Stage 3 of loading a graph file: report every problem, each with its JSON pointer and
// the node it concerns (pbrt-v4's ReportUnused: a misspelled key is an error, never ignored).
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "core/scene/json_check.h"
#include "core/util/frames.h"
#include "nodes/graph_file.h"
#include "nodes/param_json.h"

namespace envy::nodes {

using nlohmann::json;

namespace {


class Validator {
public:
    Validator(const std::string& source, const NodeRegistry& reg) : source_(source), reg_(reg) {}

    std::vector<GraphDiagnostic> run(const json& doc) {
        if (!checkKeys(doc, "", {"format", "version", "frames", "nodes", "connections", "viewer"}, "")) return out_;
        if (doc.contains("frames")) frames(doc["frames"]);
        if (doc.contains("viewer"))
            for (const ViewerStateProblem& p : validateViewerJson(doc["viewer"])) report("/viewer" + p.pointer, "", p.what);
        if (!doc.contains("nodes")) report("", "", "missing key 'nodes'");
        else nodes(doc["nodes"]);
        if (doc.contains("connections")) connections(doc["connections"]);
        return out_;
    }

private:
    void report(const std::string& pointer, const std::string& node, const std::string& what) {
        out_.push_back({source_ + ": " + (pointer.empty() ? "/" : pointer), node.empty() ? what : nodeWhere(node) + ": " + what});
    }

    /// An object whose keys are all in \p allowed; reports the others with a hint.
    bool checkKeys(const json& j, const std::string& ptr, const std::vector<std::string>& allowed, const std::string& node) {
        if (!j.is_object()) {
            report(ptr, node, "expected an object, found " + describeJson(j));
            return false;
        }
        for (auto it = j.begin(); it != j.end(); ++it)
            if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end())
                report(ptr + "/" + escapePointer(it.key()), node, "unknown key '" + it.key() + "'" + didYouMean(it.key(), allowed));
        return true;
    }

    void frames(const json& f) {
        if (!checkKeys(f, "/frames", {"start", "end"}, "")) return;
        long long range[2] = {1, 1};
        const char* names[2] = {"start", "end"};
        for (int i = 0; i < 2; ++i) {
            if (!f.contains(names[i])) {
                report("/frames", "", std::string("missing key '") + names[i] + "'");
                return;
            }
            const json& v = f[names[i]];
            if (!v.is_number_integer()) {
                report(std::string("/frames/") + names[i], "", "expected an integer frame, found " + describeJson(v));
                return;
            }
            // The one range check of frames (core/util/frames.h), as --frames has.
            if (const std::string why = frameProblem(v.get<long long>()); !why.empty()) {
                report(std::string("/frames/") + names[i], "", why);
                return;
            }
            range[i] = v.get<long long>();
        }
        if (range[1] < range[0])
            report("/frames", "", "the range ends (" + std::to_string(range[1]) + ") before it starts (" + std::to_string(range[0]) + ")");
    }

    void nodes(const json& list) {
        if (!list.is_array()) {
            report("/nodes", "", "expected an array of nodes, found " + describeJson(list));
            return;
        }
        for (size_t i = 0; i < list.size(); ++i) node(list[i], "/nodes/" + std::to_string(i));
    }

    void node(const json& n, const std::string& ptr) {
        // The id, if there is a usable one, names the node in every message about it.
        const bool named = n.is_object() && n.contains("id") && n["id"].is_string() && isIdentifier(n["id"].get<std::string>());
        if (!checkKeys(n, ptr, {"id", "type", "position", "params", "keys"}, named ? n["id"].get<std::string>() : "")) return;
        std::string id;
        if (!n.contains("id")) report(ptr, "", "missing key 'id'");
        else if (!n["id"].is_string() || !isIdentifier(n["id"].get<std::string>()))
            report(ptr + "/id", "", "a node id is a string of letters, digits and '_', not starting with a digit; found " + describeJson(n["id"]));
        else {
            id = n["id"].get<std::string>();
            if (auto [it, fresh] = nodePointers_.emplace(id, ptr); !fresh)
                report(ptr + "/id", id, "duplicate node id (first used at " + it->second + ")");
        }
        const NodeType* type = nullptr;
        if (!n.contains("type")) report(ptr, id, "missing key 'type'");
        else if (!n["type"].is_string()) report(ptr + "/type", id, "expected a node type id, found " + describeJson(n["type"]));
        else {
            const std::string t = n["type"].get<std::string>();
            type = reg_.find(t);
            if (!type) report(ptr + "/type", id, "unknown node type '" + t + "'" + didYouMean(t, reg_.ids()));
        }
        if (type && !id.empty()) types_.emplace(id, type);
        if (n.contains("position")) {
            const json& p = n["position"];
            if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
                report(ptr + "/position", id, "expected [x, y], found " + describeJson(p));
        }
        if (!type) return;  // parameters cannot be checked against an unknown type
        std::vector<std::string> names;
        for (const ParamSpec& s : type->params) names.push_back(s.name);
        auto specFor = [&](const std::string& name, const std::string& at) -> const ParamSpec* {
            const ParamSpec* s = type->findParam(name);
            if (!s) report(at, id, "unknown parameter '" + name + "' of " + type->id + didYouMean(name, names));
            return s;
        };
        if (n.contains("params")) {
            const json& params = n["params"];
            if (!params.is_object()) report(ptr + "/params", id, "expected an object of parameters, found " + describeJson(params));
            else
                for (auto it = params.begin(); it != params.end(); ++it) {
                    const std::string at = ptr + "/params/" + escapePointer(it.key());
                    if (const ParamSpec* s = specFor(it.key(), at)) value(*s, it.value(), at, id);
                }
        }
        outputs(*type, n, ptr, id);
        if (n.contains("keys")) {
            const json& keys = n["keys"];
            if (!keys.is_object()) {
                report(ptr + "/keys", id, "expected an object of keyframe lists, found " + describeJson(keys));
                return;
            }
            for (auto it = keys.begin(); it != keys.end(); ++it) {
                const std::string at = ptr + "/keys/" + escapePointer(it.key());
                const ParamSpec* s = specFor(it.key(), at);
                if (!s) continue;
                if (s->keyframeable() && n.contains("params") && n["params"].is_object() && n["params"].contains(it.key()))
                    report(at, id, "parameter '" + it.key() + "' is both constant (in \"params\") and keyframed");
                keyframes(*s, it.value(), at, id);
            }
        }
    }

    /// Two nodes that write one file overwrite each other without a word: an error (issue 12).
    /// Paths are compared as written, normalised ("out/./a.exr" is "out/a.exr").
    void outputs(const NodeType& type, const json& n, const std::string& ptr, const std::string& id) {
        for (const ParamSpec& s : type.params) {
            if (s.type != ParamType::Path || !s.exclusiveOutput) continue;
            const bool given = n.contains("params") && n["params"].is_object() && n["params"].contains(s.name);
            const json* v = given ? &n["params"][s.name] : nullptr;
            const std::string* def = std::get_if<std::string>(&s.defaultValue);
            const std::string path = v ? (v->is_string() ? v->get<std::string>() : "") : (def ? *def : "");
            if (path.empty()) continue;
            const std::string key = std::filesystem::path(path).lexically_normal().string();
            const std::string at = given ? ptr + "/params/" + escapePointer(s.name) : ptr;
            if (auto [it, fresh] = outputs_.emplace(key, std::make_pair(id, at)); !fresh)
                report(at, id, "writes '" + path + "', as node '" + it->second.first + "' does (" + it->second.second +
                                   "): one would overwrite the other");
        }
    }

    void value(const ParamSpec& s, const json& j, const std::string& at, const std::string& id) {
        std::string why;
        auto v = paramFromJson(s, j, &why);
        if (v) why = checkParamValue(s, *v);
        if (!why.empty()) report(at, id, "parameter '" + s.name + "': " + why);
    }

    void keyframes(const ParamSpec& s, const json& list, const std::string& at, const std::string& id) {
        if (!s.keyframeable()) {
            report(at, id, "parameter '" + s.name + "' (" + std::string(paramTypeName(s.type)) + ") cannot be keyframed");
            return;
        }
        if (!list.is_array() || list.empty()) {
            report(at, id, "expected a non-empty array of keys, found " + describeJson(list));
            return;
        }
        long long previous = 0;
        for (size_t i = 0; i < list.size(); ++i) {
            const std::string kp = at + "/" + std::to_string(i);
            const json& k = list[i];
            if (!checkKeys(k, kp, {"frame", "value", "interp"}, id)) continue;
            if (!k.contains("frame") || !k["frame"].is_number_integer())
                report(kp + "/frame", id, "expected an integer frame, found " + (k.contains("frame") ? describeJson(k["frame"]) : "nothing"));
            else {
                const long long f = k["frame"].get<long long>();
                if (const std::string why = frameProblem(f); !why.empty()) report(kp + "/frame", id, why);
                else if (i > 0 && f <= previous)
                    report(kp + "/frame", id, "keys must be in increasing frame order (frame " + std::to_string(f) + " after frame " +
                                                  std::to_string(previous) + ")");
                previous = f;
            }
            if (!k.contains("value")) report(kp, id, "missing key 'value'");
            else value(s, k["value"], kp + "/value", id);
            if (k.contains("interp")) {
                const json& ij = k["interp"];
                auto interp = ij.is_string() ? parseInterp(ij.get<std::string>()) : std::nullopt;
                if (!interp) report(kp + "/interp", id, "expected \"linear\", \"smooth\" or \"step\", found " + describeJson(ij));
                else if (std::string why = checkInterp(s, *interp); !why.empty()) report(kp + "/interp", id, why);
            }
        }
    }

    /// "node.port" → endpoint, or reports why not.
    std::optional<Endpoint> endpoint(const json& c, const char* key, const std::string& ptr) {
        if (!c.contains(key)) {
            report(ptr, "", std::string("missing key '") + key + "'");
            return std::nullopt;
        }
        const json& j = c[key];
        const std::string at = ptr + "/" + key;
        const std::string s = j.is_string() ? j.get<std::string>() : "";
        const size_t dot = s.find('.');
        if (dot == std::string::npos || !isIdentifier(s.substr(0, dot)) || !isIdentifier(s.substr(dot + 1))) {
            report(at, "", "expected \"node.port\", found " + describeJson(j));
            return std::nullopt;
        }
        Endpoint e{s.substr(0, dot), s.substr(dot + 1)};
        auto it = types_.find(e.node);
        if (it == types_.end()) {
            // A node whose type is unknown was reported already; only a missing node is news.
            if (!nodePointers_.count(e.node)) {
                std::vector<std::string> ids;
                for (const auto& [nid, p] : nodePointers_) ids.push_back(nid);
                report(at, "", "dangling connection: no node '" + e.node + "'" + didYouMean(e.node, ids));
            }
            return std::nullopt;
        }
        const NodeType& t = *it->second;
        const bool output = std::string(key) == "from";
        const auto& ports = output ? t.outputs : t.inputs;
        const auto& other = output ? t.inputs : t.outputs;
        for (const PortSpec& p : ports)
            if (p.name == e.port) return e;
        std::vector<std::string> names;
        for (const PortSpec& p : ports) names.push_back(p.name);
        std::string hint = didYouMean(e.port, names);
        for (const PortSpec& p : other)
            if (p.name == e.port) hint = " ('" + e.port + "' is an " + (output ? "input" : "output") + ")";
        report(at, e.node, "dangling connection: " + t.id + " has no " + (output ? "output" : "input") + " '" + e.port + "'" + hint);
        return std::nullopt;
    }

    void connections(const json& list) {
        if (!list.is_array()) {
            report("/connections", "", "expected an array of connections, found " + describeJson(list));
            return;
        }
        std::map<Endpoint, std::pair<Endpoint, std::string>> into;  // input → (output, pointer)
        std::map<std::string, std::set<std::string>> next;
        std::map<std::pair<std::string, std::string>, std::string> edgePointer;
        for (size_t i = 0; i < list.size(); ++i) {
            const std::string ptr = "/connections/" + std::to_string(i);
            const json& c = list[i];
            if (!checkKeys(c, ptr, {"from", "to"}, "")) continue;
            auto from = endpoint(c, "from", ptr);
            auto to = endpoint(c, "to", ptr);
            if (!from || !to) continue;
            const PortSpec& out = types_.at(from->node)->outputs[size_t(types_.at(from->node)->outputIndex(from->port))];
            const PortSpec& in = types_.at(to->node)->inputs[size_t(types_.at(to->node)->inputIndex(to->port))];
            if (out.type != in.type) {
                report(ptr, to->node, "type mismatch: '" + from->str() + "' carries " + std::string(portTypeName(out.type)) + " but '" +
                                          to->str() + "' takes " + std::string(portTypeName(in.type)));
                continue;
            }
            if (auto it = into.find(*to); it != into.end()) {
                if (it->second.first == *from)
                    report(ptr, to->node, "duplicate connection '" + from->str() + "' → '" + to->str() + "' (also at " + it->second.second + ")");
                else
                    report(ptr, to->node, "input '" + to->str() + "' is already connected (from '" + it->second.first.str() + "' at " +
                                              it->second.second + "); an input takes one connection");
                continue;
            }
            into.emplace(*to, std::make_pair(*from, ptr));
            next[from->node].insert(to->node);
            edgePointer.emplace(std::make_pair(from->node, to->node), ptr);
        }
        // Cycles: build the graph of the accepted connections and look for one.
        GraphData g;
        for (const auto& [to, fromPtr] : into) g.inputs.emplace(to, fromPtr.first);
        for (const auto& [id, t] : types_) g.nodes.emplace(id, nullptr);
        const std::vector<std::string> cycle = g.findCycle();
        if (!cycle.empty()) {
            std::string path;
            for (const std::string& id : cycle) path += (path.empty() ? "'" : " → '") + id + "'";
            const std::string ptr = edgePointer.at({cycle[cycle.size() - 2], cycle.back()});
            report(ptr, cycle.back(), "the connections form a cycle: " + path);
        }
    }

    const std::string& source_;
    const NodeRegistry& reg_;
    std::vector<GraphDiagnostic> out_;
    std::map<std::string, std::string> nodePointers_;    ///< node id → pointer of its first definition
    std::map<std::string, const NodeType*> types_;       ///< node id → type, for known types
    std::map<std::string, std::pair<std::string, std::string>> outputs_;  ///< file written → (node id, pointer)
};

}  // namespace

std::vector<GraphDiagnostic> validateGraphJson(const json& doc, const std::string& source, const NodeRegistry& reg) {
    return Validator(source, reg).run(doc);
}

}  // namespace envy::nodes
