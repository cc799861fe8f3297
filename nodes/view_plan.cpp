#include "nodes/view_plan.h"

#include <optional>

#include "core/util/error.h"
#include "nodes/map_view.h"

namespace envy::nodes {

namespace {

constexpr const char* kRender = "envy.Render";

const PortSpec* outputOf(const Node& n, const std::string& output) {
    if (n.type->outputs.empty()) return nullptr;
    if (output.empty()) return &n.type->outputs.front();
    const int i = n.type->outputIndex(output);
    return i < 0 ? nullptr : &n.type->outputs[size_t(i)];
}

bool isRender(const Node* n) { return n && n->type->id == kRender; }

/// The first Render fed (directly or not) by \p id whose scene is connected, else any such
/// Render by id; null if none.
const Node* templateRender(const GraphData& g, const std::string& id) {
    for (const std::string& d : g.downstreamOf(id))
        if (const Node* n = g.findNode(d); isRender(n) && n != g.findNode(id) && g.sourceOf({d, "scene"})) return n;
    for (const auto& [nid, n] : g.nodes)
        if (isRender(n.get()) && g.sourceOf({nid, "scene"})) return n.get();
    return nullptr;
}

/// A Scene output that \p id reads (its "scene" input), else the first Scene node's.
std::optional<Endpoint> sceneFor(const GraphData& g, const std::string& id) {
    if (const Endpoint* s = g.sourceOf({id, "scene"})) return *s;
    for (const auto& [nid, n] : g.nodes)
        for (const PortSpec& p : n->type->outputs)
            if (p.type == PortType::Scene) return Endpoint{nid, p.name};
    return std::nullopt;
}

/// A copy of \p n with "show" set to \p layer.
std::shared_ptr<Node> withShow(const Node& n, ImageLayer layer) {
    auto copy = std::make_shared<Node>(n);
    const int i = n.type->paramIndex("show");
    copy->params[size_t(i)] = Param(ParamValue(std::string(toString(layer))));
    return copy;
}

/// The Select nearest upstream of output (node, port), following Layers inputs.
std::string selectUpstream(const GraphData& g, std::string node) {
    for (size_t guard = 0; guard <= g.nodes.size(); ++guard) {
        const Node* n = g.findNode(node);
        if (!n) return {};
        if (n->type->id == "envy.Select") return node;
        const Endpoint* next = nullptr;
        for (const PortSpec& in : n->type->inputs)
            if (in.type == PortType::Layers)
                if ((next = g.sourceOf({node, in.name}))) break;
        if (!next) return {};
        node = next->node;
    }
    return {};
}

/// Sets plan.renderNode to a Render lighting the scene with output \p map (EnvMap or Layers).
void addViewerRender(GraphData& g, ViewPlan& plan, const Endpoint& map, PortType type) {
    const Node* tmpl = templateRender(g, map.node);
    std::optional<Endpoint> scene;
    if (tmpl) scene = *g.sourceOf({tmpl->id, "scene"});
    else scene = sceneFor(g, map.node);
    if (!scene) {
        plan.renderNote = "no Scene in the graph to light with this map";
        return;
    }
    std::shared_ptr<Node> n;
    if (tmpl) {
        n = std::make_shared<Node>(*tmpl);  // the user's terms and background
    } else {
        n = std::make_shared<Node>();
        n->type = builtinNodeRegistry().find(kRender);
        if (!n->type) throw Error("view", "the envy.Render node type is not registered");
        for (const ParamSpec& p : n->type->params) n->params.emplace_back(p.defaultValue);
    }
    const std::string id = viewerRenderId(map.node);
    n->id = id;
    const ImageLayer layer = type == PortType::Layers ? plan.layer : ImageLayer::Sum;
    if (type != PortType::Layers && plan.layer != ImageLayer::Sum)
        plan.renderNote = "an EnvMap has no layers: the render shows it whole";
    g.nodes[id] = withShow(*n, layer);
    for (auto it = g.inputs.begin(); it != g.inputs.end();)  // a copied Render's connections are not its
        it = it->first.node == id ? g.inputs.erase(it) : std::next(it);
    g.inputs[{id, "scene"}] = *scene;
    g.inputs[{id, type == PortType::Layers ? "layers" : "envmap"}] = map;
    plan.renderNode = id;
}

/// The scene output the plan's render reads, if any.
std::optional<Endpoint> renderScene(const GraphData& g, const ViewPlan& plan) {
    if (plan.renderNode.empty()) return std::nullopt;
    const Endpoint* s = g.sourceOf({plan.renderNode, "scene"});
    return s ? std::optional<Endpoint>(*s) : std::nullopt;
}

}  // namespace

std::string viewerRenderId(const std::string& node) { return "viewer:" + node; }

ViewPlan planView(const std::shared_ptr<const GraphData>& graph, const std::string& viewed, const std::string& output,
                  ImageLayer layer, const std::string& strokeNode) {
    if (!graph) throw Error("view", "no graph");
    auto g = std::make_shared<GraphData>(*graph);
    ViewPlan plan;
    plan.layer = layer;
    const Node* n = g->findNode(viewed);
    if (!n) throw Error(nodeWhere(viewed), "no such node to view");
    const PortSpec* out = outputOf(*n, output);
    if (!out) throw Error(nodeWhere(viewed), output.empty() ? "has no output to view" : "has no output '" + output + "'");

    if (out->type == PortType::Image) {
        plan.renderNode = viewed;
        if (isRender(n)) {
            const Endpoint* lay = g->sourceOf({viewed, "layers"});
            const Endpoint* env = g->sourceOf({viewed, "envmap"});
            if (lay) g->nodes[viewed] = withShow(*n, layer);
            else if (layer != ImageLayer::Sum) plan.renderNote = "this Render is lit by an EnvMap: it shows it whole";
            if (lay || env) {
                plan.mapNode = (lay ? lay : env)->node;
                plan.mapOutput = (lay ? lay : env)->port;
            } else {
                plan.mapNote = "the Render's light input is not connected";
            }
        } else {
            plan.mapNote = "an image has no map";
        }
    } else if (out->type == PortType::Layers || out->type == PortType::EnvMap) {
        plan.mapNode = viewed;
        plan.mapOutput = out->name;
        addViewerRender(*g, plan, {viewed, out->name}, out->type);
    } else {
        plan.mapNote = "a Scene has no map: view an EnvMap, Layers or Render output";
        for (const std::string& d : g->downstreamOf(viewed))
            if (const Node* r = g->findNode(d); isRender(r) && d != viewed) {
                plan.renderNode = d;
                break;
            }
        if (plan.renderNode.empty()) plan.renderNote = "no Render reads this Scene";
    }

    // Painting on a stroke node needs the image of its own scene (core/edit/strokes.h:
    // strokes are pixels of that image).
    if (const Node* s = g->findNode(strokeNode); s && s->type->paramIndex("strokes") >= 0) {
        const Endpoint* want = g->sourceOf({strokeNode, "scene"});
        const std::optional<Endpoint> have = renderScene(*g, plan);
        if (want && (!have || *have != *want)) {
            const PortSpec* sOut = outputOf(*s, "");
            if (sOut && (sOut->type == PortType::Layers || sOut->type == PortType::EnvMap)) {
                plan.renderNode.clear();
                addViewerRender(*g, plan, {strokeNode, sOut->name}, sOut->type);
                // The Render copied from the template reads the stroke node's scene.
                if (!plan.renderNode.empty()) g->inputs[{plan.renderNode, "scene"}] = *want;
                plan.renderNote = "showing the scene " + strokeNode + " is painted on";
            }
        }
    }
    if (!plan.mapNode.empty()) plan.deltaNode = selectUpstream(*g, plan.mapNode);
    plan.graph = std::move(g);
    return plan;
}

}  // namespace envy::nodes
