// The viewer's stroke edits (nodes/stroke_edit.h): groups per node type, adding and erasing one
// stroke, the hit test, and which Render a stroke node is painted on.
#include <gtest/gtest.h>

#include "nodes/stroke_edit.h"

namespace envy::nodes {
namespace {

using nlohmann::json;

TEST(StrokeEdit, EveryStrokeNodeTypeHasItsTwoGroups) {
    EXPECT_EQ(strokeGroupsOf("envy.Select"), (std::array<std::string, 2>{"in", "out"}));
    EXPECT_EQ(strokeGroupsOf("envy.TranslateHighlight"), (std::array<std::string, 2>{"reference", "target"}));
    EXPECT_EQ(strokeGroupsOf("envy.TranslateShadow"), (std::array<std::string, 2>{"reference", "target"}));
    EXPECT_FALSE(takesStrokes("envy.Render"));
    // Every built-in type with a strokes parameter is one the viewer paints on, and no other.
    for (const NodeType* t : builtinNodeRegistry().types()) EXPECT_EQ(takesStrokes(t->id), t->paramIndex("strokes") >= 0) << t->id;
}

TEST(StrokeEdit, AddingAndErasingOneStrokeKeepsTheOthers) {
    json s = withStroke(json(), "in", {{1, 2}, {3, 4}}, 2.5);
    s = withStroke(s, "in", {{10, 10}}, 1);
    s = withStroke(s, "out", {{20, 20}}, 3);
    EXPECT_EQ(s, json::parse(R"({"in": [{"points": [[1, 2], [3, 4]], "radius": 2.5}, {"points": [[10, 10]], "radius": 1}],
                                 "out": [{"points": [[20, 20]], "radius": 3}]})"));
    json e = withoutStroke(s, {"in", 0});
    EXPECT_EQ(e["in"], json::parse(R"([{"points": [[10, 10]], "radius": 1}])"));
    EXPECT_EQ(e["out"], s["out"]);
    e = withoutStroke(e, {"out", 0});
    EXPECT_FALSE(e.contains("out"));  // an emptied group goes, as strokesToJson writes it
    EXPECT_EQ(withoutStroke(e, {"out", 0}), e);  // nothing there: unchanged
    EXPECT_EQ(withoutStroke(e, {"in", 7}), e);
}

TEST(StrokeEdit, TheHitTestFindsTheStrokeDrawnOnTop) {
    const json s = json::parse(R"({"in": [{"points": [[0, 0], [20, 0]], "radius": 2}, {"points": [[30, 30]]}],
                                   "out": [{"points": [[10, 1]], "radius": 2}], "target": [{"points": [[50, 50]]}]})");
    const std::array<std::string, 2> sel{"in", "out"};
    EXPECT_EQ(strokeUnder(s, sel, {5, 1}, 0), (StrokeRef{"in", 0}));
    EXPECT_EQ(strokeUnder(s, sel, {10, 1}, 0), (StrokeRef{"out", 0}));  // out is drawn over in
    EXPECT_EQ(strokeUnder(s, sel, {34, 34}, 0), (StrokeRef{"in", 1}));  // default radius 6: √32 < 6
    EXPECT_EQ(strokeUnder(s, sel, {5, 3}, 0), std::nullopt);
    EXPECT_EQ(strokeUnder(s, sel, {5, 3}, 1.5f), (StrokeRef{"in", 0}));
    EXPECT_EQ(strokeUnder(s, sel, {50, 50}, 0), std::nullopt);  // another node type's group
    EXPECT_EQ(strokeUnder(json::parse(R"({"in": [{"points": "bad"}]})"), sel, {0, 0}, 5), std::nullopt);
}

/// env, scene → sel → fix → render (scene) and a second scene's render2 fed by fix too.
Graph canvasGraph() {
    Graph g;
    g.addNode("envy.EnvMap", "env");
    g.addNode("envy.Scene", "scene");
    g.addNode("envy.Scene", "scene2");
    g.addNode("envy.Select", "sel");
    g.addNode("envy.TranslateShadow", "move");
    g.addNode("envy.Merge", "merge");
    g.addNode("envy.Render", "render");
    g.addNode("envy.Render", "other");
    g.addNode("envy.Render", "a_render");
    g.connect({"env", "envmap"}, {"sel", "envmap"});
    g.connect({"scene", "scene"}, {"sel", "scene"});
    g.connect({"sel", "layers"}, {"move", "layers"});
    g.connect({"move", "layers"}, {"merge", "layers"});
    g.connect({"scene", "scene"}, {"render", "scene"});
    g.connect({"merge", "envmap"}, {"render", "envmap"});
    g.connect({"scene2", "scene"}, {"a_render", "scene"});
    g.connect({"move", "layers"}, {"a_render", "layers"});
    g.connect({"scene", "scene"}, {"other", "scene"});
    g.connect({"env", "envmap"}, {"other", "envmap"});
    return g;
}

TEST(StrokeEdit, StrokesArePaintedOnTheRenderOfTheirSceneDownstream) {
    Graph g = canvasGraph();
    // a_render renders another scene, other is not downstream: only render qualifies.
    EXPECT_EQ(strokeCanvasOf(g.data(), "sel").render, "render");
    EXPECT_EQ(strokeCanvasOf(g.data(), "sel", "other").render, "render");
    EXPECT_EQ(strokeCanvasOf(g.data(), "move").error,
              "node 'move': connect its scene input: strokes are painted on that scene's render");
    g.connect({"scene", "scene"}, {"move", "scene"});
    EXPECT_EQ(strokeCanvasOf(g.data(), "move").render, "render");
    // A second Render of the same scene downstream: the viewed one is preferred, then "render".
    g.addNode("envy.Render", "b_render");
    g.connect({"scene", "scene"}, {"b_render", "scene"});
    g.connect({"move", "layers"}, {"b_render", "layers"});
    EXPECT_EQ(strokeCanvasOf(g.data(), "sel", "b_render").render, "b_render");
    EXPECT_EQ(strokeCanvasOf(g.data(), "sel", "scene").render, "render");
    g.removeNode("render");
    EXPECT_EQ(strokeCanvasOf(g.data(), "sel").render, "b_render");
    g.removeNode("b_render");
    EXPECT_EQ(strokeCanvasOf(g.data(), "sel").error,
              "node 'sel': no Render node downstream renders its scene ('scene'), so there is no image to paint its "
              "strokes on: add a Render fed by it");
    EXPECT_EQ(strokeCanvasOf(g.data(), "merge").error, "node 'merge': envy.Merge takes no strokes");
}

TEST(StrokeEdit, TheFirstStrokeSetsTheFrameAndLaterOnesMustBeOnIt) {
    const nlohmann::json none = nlohmann::json::object();
    // No strokes yet: painting on frame 5 of a graph starting at 1 moves the frame to 5.
    StrokeFramePlan p = strokeFrameForPaint(none, 0, 1, 5);
    ASSERT_TRUE(p.setFrame);
    EXPECT_EQ(*p.setFrame, 5);
    EXPECT_TRUE(p.refusal.empty());
    // Already on that frame (0 means the first frame): nothing to change.
    EXPECT_FALSE(strokeFrameForPaint(none, 0, 1, 1).setFrame);
    EXPECT_FALSE(strokeFrameForPaint(none, 5, 1, 5).setFrame);
    // Strokes drawn on frame 1, painting on 3: refused, naming the frame.
    const nlohmann::json drawn = withStroke(none, "in", {Vec2(1, 2)}, 3);
    p = strokeFrameForPaint(drawn, 0, 1, 3);
    EXPECT_FALSE(p.setFrame);
    EXPECT_NE(p.refusal.find("frame 1"), std::string::npos) << p.refusal;
    EXPECT_TRUE(strokeFrameForPaint(drawn, 3, 1, 3).refusal.empty());
}

}  // namespace
}  // namespace envy::nodes
