#include "nodes/graph_clipboard.h"

#include <algorithm>
#include <cctype>
#include <map>

#include "nodes/graph_file.h"
#include "nodes/paths.h"

namespace envy::nodes {

std::string copyFragment(const GraphData& g, const std::vector<std::string>& ids) {
    GraphData part;
    part.frames = g.frames;
    part.baseDir = g.baseDir;
    for (const std::string& id : ids) {
        const Node* n = g.findNode(id);
        if (!n) continue;
        auto copy = std::make_shared<Node>(*n);
        // Absolute paths: the fragment names the same files wherever it is pasted.
        for (size_t i = 0; i < copy->type->params.size(); ++i)
            if (copy->type->params[i].type == ParamType::Path && !copy->params[i].isAnimated())
                if (const auto* s = std::get_if<std::string>(&copy->params[i].constant()); s && !s->empty())
                    copy->params[i] = Param(ParamValue(resolvePath(g.baseDir, *s)));
        part.nodes[id] = std::move(copy);
    }
    for (const auto& [to, from] : g.inputs)
        if (part.nodes.count(to.node) && part.nodes.count(from.node)) part.inputs[to] = from;
    return graphToText(part, g.baseDir);
}

std::string uniqueNodeId(const GraphData& g, const std::string& wanted, const std::vector<std::string>& taken) {
    auto free = [&](const std::string& id) {
        return !g.findNode(id) && std::find(taken.begin(), taken.end(), id) == taken.end();
    };
    if (free(wanted)) return wanted;
    // "blur12" → stem "blur", so a copy of blur1 is blur2 rather than blur11.
    std::string stem = wanted;
    while (!stem.empty() && std::isdigit(static_cast<unsigned char>(stem.back()))) stem.pop_back();
    if (stem.empty()) stem = wanted + "_";
    for (int n = 1;; ++n)
        if (std::string id = stem + std::to_string(n); free(id)) return id;
}

std::vector<std::string> pasteFragment(Graph& g, const std::string& text, glm::dvec2 offset) {
    // Parse and validate everything first: a bad fragment changes nothing.
    const GraphData part = parseGraph(text, "clipboard", g.data().baseDir, g.registry());
    std::map<std::string, std::string> rename;
    std::vector<std::string> order, fresh;
    for (const std::string& id : part.dataFlowOrder()) {
        const std::string to = uniqueNodeId(g.data(), id, fresh);
        rename[id] = to;
        fresh.push_back(to);
        order.push_back(id);
    }
    // The fragment is valid on its own and every id is free, so these mutations cannot be
    // refused; they all happen in one turn of the GUI's loop, which makes them one undo step.
    for (const std::string& id : order) {
        const Node& n = *part.findNode(id);
        const std::string& to = rename[id];
        g.addNode(n.type->id, to, n.position + offset);
        for (size_t i = 0; i < n.type->params.size(); ++i)
            if (!(n.params[i] == g.data().findNode(to)->params[i])) g.setParam(to, n.type->params[i].name, n.params[i]);
    }
    for (const Connection& c : part.connections())
        g.connect({rename[c.from.node], c.from.port}, {rename[c.to.node], c.to.port});
    return fresh;
}

}  // namespace envy::nodes
