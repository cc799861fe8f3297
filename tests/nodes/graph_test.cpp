// The graph model: checked mutations with messages naming the node, observers, snapshots.
#include <gtest/gtest.h>

#include "nodes/graph.h"
#include "test_types.h"

namespace envy::nodes {
namespace {

using testing::testRegistry;

template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

/// Records every event as a line.
struct Recorder : GraphObserver {
    std::vector<std::string> log;
    void nodeAdded(const Graph&, const std::string& id) override { log.push_back("+" + id); }
    void nodeRemoved(const Graph&, const std::string& id) override { log.push_back("-" + id); }
    void paramChanged(const Graph&, const std::string& n, const std::string& p) override { log.push_back("param " + n + "." + p); }
    void nodeMoved(const Graph&, const std::string& id) override { log.push_back("move " + id); }
    void connectionAdded(const Graph&, const Connection& c) override { log.push_back(c.from.str() + " -> " + c.to.str()); }
    void connectionRemoved(const Graph&, const Connection& c) override { log.push_back(c.from.str() + " -/- " + c.to.str()); }
    void frameRangeChanged(const Graph&) override { log.push_back("frames"); }
    void graphReset(const Graph&) override { log.push_back("reset"); }
};

TEST(Graph, AddNodePicksIdsAndChecksThem) {
    Graph g(testRegistry());
    EXPECT_EQ(g.addNode("envy.Merge"), "merge1");
    EXPECT_EQ(g.addNode("envy.Merge"), "merge2");
    EXPECT_EQ(g.addNode("envy.Merge", "keep"), "keep");
    EXPECT_EQ(errorOf([&] { g.addNode("envy.Merge", "keep"); }), "node 'keep': a node with this id exists");
    EXPECT_EQ(errorOf([&] { g.addNode("envy.Merge", "2x"); }),
              "node '2x': a node id is a letter or '_' followed by letters, digits or '_'");
    EXPECT_EQ(errorOf([&] { g.addNode("envy.Mrege"); }), "unknown node type 'envy.Mrege' (did you mean 'envy.Merge'?)");
    // Every parameter starts at its default.
    const std::string b = g.addNode("envy.Brightness");
    EXPECT_EQ(std::get<double>(g.data().findNode(b)->param("scale").constant()), 1.0);
}

TEST(Graph, ParameterChangesAreChecked) {
    Graph g(testRegistry());
    g.addNode("envy.Brightness", "b");
    EXPECT_EQ(errorOf([&] { g.setParam("b", "scale", -1.0); }), "node 'b': parameter 'scale': -1 is out of range [0, 1000000]");
    EXPECT_EQ(errorOf([&] { g.setParam("b", "scael", 1.0); }),
              "node 'b': envy.Brightness has no parameter 'scael' (did you mean 'scale'?)");
    EXPECT_EQ(errorOf([&] { g.setParam("b", "layer", 3); }), "node 'b': parameter 'layer': expected enum, found 3");
    EXPECT_EQ(errorOf([&] { g.setParam("b", "layer", std::string("fg")); }),
              "node 'b': parameter 'layer': 'fg' is not one of: foreground, background");
    EXPECT_EQ(errorOf([&] { g.setKey("b", "layer", {1, std::string("background"), Interp::Step}); }),
              "node 'b': parameter 'layer' (enum) cannot be keyframed");
    EXPECT_EQ(errorOf([&] { g.setParam("nope", "scale", 1.0); }), "node 'nope': no such node");
    g.setKey("b", "scale", {1, 2.0, Interp::Linear});
    g.setKey("b", "scale", {5, 4.0, Interp::Smooth});
    EXPECT_EQ(g.data().findNode("b")->param("scale").keys().size(), 2u);
    // A constant replaces the animation.
    g.setParam("b", "scale", 3.0);
    EXPECT_FALSE(g.data().findNode("b")->param("scale").isAnimated());
}

TEST(Graph, ConnectionsTypeCheckAndRefuseCycles) {
    Graph g(testRegistry());
    g.addNode("test.Const", "c");
    g.addNode("test.Split", "s");
    g.addNode("envy.Merge", "m");
    g.addNode("envy.Brightness", "b");
    g.connect({"c", "envmap"}, {"s", "envmap"});
    EXPECT_EQ(errorOf([&] { g.connect({"c", "envmap"}, {"m", "layers"}); }),
              "node 'm': type mismatch: 'c.envmap' carries EnvMap but 'm.layers' takes Layers");
    g.connect({"s", "layers"}, {"b", "layers"});
    EXPECT_EQ(errorOf([&] { g.connect({"s", "layers"}, {"b", "layers"}); }),
              "node 'b': input 'b.layers' is already connected (from 's.layers')");
    EXPECT_EQ(errorOf([&] { g.connect({"s", "layer"}, {"m", "layers"}); }),
              "node 'm': node 's' (test.Split) has no output 'layer' (did you mean 'layers'?)");
    EXPECT_EQ(errorOf([&] { g.connect({"x", "layers"}, {"m", "layers"}); }), "node 'm': no node 'x' (connection from 'x.layers')");
    g.connect({"b", "layers"}, {"m", "layers"});
    g.addNode("test.Add", "a");
    g.connect({"m", "envmap"}, {"a", "a"});
    EXPECT_EQ(errorOf([&] { g.connect({"a", "envmap"}, {"s", "envmap"}); }),
              "node 's': input 's.envmap' is already connected (from 'c.envmap')");
    g.disconnect({"s", "envmap"});
    EXPECT_EQ(errorOf([&] { g.connect({"a", "envmap"}, {"s", "envmap"}); }),
              "node 's': connecting 'a.envmap' to 's.envmap' would close a cycle: 's' → 'b' → 'm' → 'a' → 's'");
    EXPECT_EQ(errorOf([&] { g.connect({"a", "envmap"}, {"a", "b"}); }),
              "node 'a': connecting 'a.envmap' to 'a.b' would connect a node to itself");
    EXPECT_TRUE(g.data().findCycle().empty());
}

TEST(Graph, ObserversHearEveryChangeInOrder) {
    Graph g(testRegistry());
    Recorder r;
    g.addObserver(&r);
    g.addNode("test.Const", "c");
    g.addNode("test.Add", "a");
    g.connect({"c", "envmap"}, {"a", "a"});
    g.setParam("a", "gain", 2.0);
    g.setParam("a", "gain", 2.0);  // no change, no event
    g.setPosition("a", {10, 20});
    g.setFrameRange({1, 24});
    g.removeNode("c");  // its connection goes first
    g.reset(GraphData{});
    g.removeObserver(&r);
    g.addNode("test.Const", "quiet");
    EXPECT_EQ(r.log, (std::vector<std::string>{"+c", "+a", "c.envmap -> a.a", "param a.gain", "move a", "frames",
                                                "c.envmap -/- a.a", "-c", "reset"}));
    EXPECT_EQ(g.revision(), 10u);  // nine events heard, one after the observer left
}

TEST(Graph, FailedMutationsChangeNothing) {
    Graph g(testRegistry());
    g.addNode("envy.Brightness", "b");
    const uint64_t rev = g.revision();
    auto before = g.snapshot();
    EXPECT_THROW(g.setParam("b", "scale", Param::animated({{1, 2.0, Interp::Linear}, {2, -5.0, Interp::Linear}})), Error);
    EXPECT_THROW(g.setFrameRange({10, 1}), Error);
    EXPECT_EQ(g.revision(), rev);
    EXPECT_EQ(g.data().findNode("b")->param("scale"), before->findNode("b")->param("scale"));
}

TEST(Graph, SnapshotsShareUnchangedNodes) {
    Graph g(testRegistry());
    g.addNode("test.Const", "c");
    g.addNode("test.Add", "a");
    auto s1 = g.snapshot();
    g.setParam("a", "gain", 5.0);
    auto s2 = g.snapshot();
    EXPECT_EQ(s1->nodes.at("c"), s2->nodes.at("c"));  // same object: copy on write
    EXPECT_NE(s1->nodes.at("a"), s2->nodes.at("a"));
    EXPECT_EQ(std::get<double>(s1->findNode("a")->param("gain").constant()), 1.0);
}

TEST(Graph, FindCycleReportsThePath) {
    GraphData d;
    for (const char* id : {"a", "b", "c"}) d.nodes.emplace(id, nullptr);
    d.inputs[{"b", "in"}] = {"a", "out"};
    d.inputs[{"c", "in"}] = {"b", "out"};
    EXPECT_TRUE(d.findCycle().empty());
    d.inputs[{"a", "in"}] = {"c", "out"};
    EXPECT_EQ(d.findCycle(), (std::vector<std::string>{"a", "b", "c", "a"}));
}

TEST(Graph, DataFlowOrderPutsEveryNodeAfterItsInputs) {
    // z → y → x (by id the reverse of the flow), w left of everything but fed by y,
    // v alone on the far right; y feeds x twice (two inputs).
    GraphData d;
    auto node = [&](const char* id, double x) {
        auto n = std::make_shared<Node>();
        n->id = id;
        n->position = {x, 0.0};
        d.nodes.emplace(id, n);
    };
    node("z", 0);
    node("y", 100);
    node("x", 200);
    node("w", -50);
    node("v", 500);
    d.inputs[{"y", "in"}] = {"z", "out"};
    d.inputs[{"x", "a"}] = {"y", "out"};
    d.inputs[{"x", "b"}] = {"y", "out"};
    d.inputs[{"w", "in"}] = {"y", "out"};
    // z and v are ready first: z is further left. After y, w (x = −50) before x (200).
    EXPECT_EQ(d.dataFlowOrder(), (std::vector<std::string>{"z", "y", "w", "x", "v"}));
    // Nodes on a cycle still appear, after the rest.
    d.inputs[{"z", "in"}] = {"x", "out"};
    EXPECT_EQ(d.dataFlowOrder(), (std::vector<std::string>{"v", "w", "x", "y", "z"}));
}

}  // namespace
}  // namespace envy::nodes
