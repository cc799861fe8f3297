#include "nodes/node_search.h"

#include <algorithm>
#include <cctype>
#include <tuple>

namespace envy::nodes {

namespace {

std::string folded(std::string_view s) {
    std::string out;
    for (char c : s)
        if (c != ' ') out += char(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

/// 0 best … 4 no match.
int rank(const NodeType& t, const std::string& q) {
    if (q.empty()) return 0;
    const std::string name = folded(t.displayName);
    if (name.rfind(q, 0) == 0) return 0;
    // Prefix of a later word of the display name ("Translate Highlight" → "high…").
    const std::string& d = t.displayName;
    for (size_t i = 1; i < d.size(); ++i)
        if (d[i - 1] == ' ' && folded(d.substr(i)).rfind(q, 0) == 0) return 1;
    if (name.find(q) != std::string::npos) return 2;
    if (folded(t.category).find(q) != std::string::npos || folded(t.id).find(q) != std::string::npos) return 3;
    return 4;
}

}  // namespace

std::vector<const NodeType*> searchNodeTypes(const NodeRegistry& reg, std::string_view query) {
    const std::string q = folded(query);
    std::vector<std::pair<int, const NodeType*>> hits;
    for (const NodeType* t : reg.types())
        if (int r = rank(*t, q); r < 4) hits.push_back({r, t});
    std::sort(hits.begin(), hits.end(), [](const auto& a, const auto& b) {
        return std::tie(a.first, a.second->category, a.second->displayName, a.second->id) <
               std::tie(b.first, b.second->category, b.second->displayName, b.second->id);
    });
    std::vector<const NodeType*> out;
    for (const auto& h : hits) out.push_back(h.second);
    return out;
}

std::optional<Connection> connectionAfter(const GraphData& g, const std::string& after, const NodeType& type) {
    const Node* n = g.findNode(after);
    if (!n) return std::nullopt;
    for (const PortSpec& out : n->type->outputs)
        for (bool optional : {false, true})
            for (const PortSpec& in : type.inputs)
                if (in.optional == optional && in.type == out.type) return Connection{{after, out.name}, {"", in.name}};
    return std::nullopt;
}

}  // namespace envy::nodes
