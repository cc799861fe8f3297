#include "nodes/stroke_edit.h"

#include <algorithm>

#include "core/edit/strokes.h"

namespace envy::nodes {

using nlohmann::json;

std::array<std::string, 2> strokeGroupsOf(std::string_view typeId) {
    if (typeId == "envy.Select") return {"in", "out"};
    if (typeId == "envy.TranslateHighlight" || typeId == "envy.TranslateShadow") return {"reference", "target"};
    return {};
}

json withStroke(json strokes, const std::string& group, const std::vector<Vec2>& points, double radius) {
    if (!strokes.is_object()) strokes = json::object();
    json pts = json::array();
    for (const Vec2& p : points) pts.push_back({p.x, p.y});
    if (!strokes.contains(group) || !strokes[group].is_array()) strokes[group] = json::array();
    strokes[group].push_back({{"points", std::move(pts)}, {"radius", radius}});
    return strokes;
}

namespace {

/// One stroke of the JSON form, or nullopt if it is malformed (the node reports those).
std::optional<Stroke> strokeOf(const json& s) {
    if (!s.is_object() || !s.contains("points") || !s["points"].is_array()) return std::nullopt;
    Stroke out;
    out.radius = kDefaultStrokeRadius;
    if (s.contains("radius")) {
        if (!s["radius"].is_number()) return std::nullopt;
        out.radius = s["radius"].get<float>();
    }
    for (const json& p : s["points"]) {
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) return std::nullopt;
        out.points.emplace_back(p[0].get<float>(), p[1].get<float>());
    }
    return out;
}

}  // namespace

std::optional<StrokeRef> strokeUnder(const json& strokes, const std::array<std::string, 2>& groups, Vec2 p, float tolerance) {
    if (!strokes.is_object()) return std::nullopt;
    for (size_t g = groups.size(); g-- > 0;) {
        const std::string& name = groups[g];
        if (name.empty() || !strokes.contains(name) || !strokes[name].is_array()) continue;
        const json& list = strokes[name];
        for (size_t i = list.size(); i-- > 0;) {
            const std::optional<Stroke> s = strokeOf(list[i]);
            if (s && strokeAt({*s}, p, tolerance) == 0) return StrokeRef{name, i};
        }
    }
    return std::nullopt;
}

json withoutStroke(json strokes, const StrokeRef& ref) {
    if (!strokes.is_object() || !strokes.contains(ref.group) || !strokes[ref.group].is_array()) return strokes;
    json& list = strokes[ref.group];
    if (ref.index >= list.size()) return strokes;
    list.erase(list.begin() + std::ptrdiff_t(ref.index));
    if (list.empty()) strokes.erase(ref.group);
    return strokes;
}

StrokeCanvas strokeCanvasOf(const GraphData& g, std::string_view node, std::string_view preferred) {
    const Node* n = g.findNode(node);
    const std::string who = nodeWhere(node);
    if (!n) return {"", who + ": no such node"};
    if (!takesStrokes(n->type->id)) return {"", who + ": " + n->type->id + " takes no strokes"};
    const Endpoint* scene = g.sourceOf({std::string(node), "scene"});
    if (!scene) return {"", who + ": connect its scene input: strokes are painted on that scene's render"};
    std::vector<std::string> renders;
    for (const std::string& id : g.downstreamOf(node)) {
        const Node* d = g.findNode(id);
        if (d->type->id != "envy.Render") continue;
        const Endpoint* s = g.sourceOf({id, "scene"});
        if (s && *s == *scene) renders.push_back(id);
    }
    if (renders.empty())
        return {"", who + ": no Render node downstream renders its scene ('" + scene->node +
                        "'), so there is no image to paint its strokes on: add a Render fed by it"};
    std::sort(renders.begin(), renders.end());
    for (std::string_view want : {preferred, std::string_view("render")})
        if (std::find(renders.begin(), renders.end(), want) != renders.end()) return {std::string(want), ""};
    return {renders.front(), ""};
}

StrokeFramePlan strokeFrameForPaint(const nlohmann::json& strokes, int frameParam, int firstFrame, int currentFrame) {
    const int drawnOn = frameParam == 0 ? firstFrame : frameParam;
    if (drawnOn == currentFrame) return {};
    bool any = false;
    if (strokes.is_object())
        for (const auto& [group, list] : strokes.items()) any = any || (list.is_array() && !list.empty());
    if (!any) return {currentFrame, ""};
    return {std::nullopt, "its strokes are drawn on frame " + std::to_string(drawnOn) + ": go to frame " +
                              std::to_string(drawnOn) + " to add strokes, or clear them to draw on this frame"};
}

}  // namespace envy::nodes
