// Copy and paste of node selections (nodes/graph_clipboard.h): a fragment is a graph file of
// the selection; pasting keeps the connections inside it, renames taken ids, moves the nodes,
// and refuses a bad fragment without changing the graph.
#include "nodes/graph_clipboard.h"

#include <gtest/gtest.h>

#include "nodes/graph_file.h"
#include "nodes/undo_history.h"
#include "test_types.h"

namespace envy::nodes {
namespace {

using testing::testRegistry;

/// src → a1 → a2, and a1.b fed by other (outside any copy below).
Graph chain() {
    Graph g(testRegistry());
    g.setBaseDir("/shots/s1");
    g.addNode("test.Const", "src", {0, 0});
    g.addNode("test.Const", "other", {0, 100});
    g.addNode("test.Add", "a1", {200, 0});
    g.addNode("test.Add", "a2", {400, 0});
    g.connect({"src", "envmap"}, {"a1", "a"});
    g.connect({"other", "envmap"}, {"a1", "b"});
    g.connect({"a1", "envmap"}, {"a2", "a"});
    g.setParam("a1", "gain", 2.5);
    return g;
}

TEST(GraphClipboard, FragmentIsAGraphFileOfTheSelectionAndItsInnerConnections) {
    const Graph g = chain();
    const std::string text = copyFragment(g.data(), {"a1", "a2", "nosuch"});
    // An independent reading: the fragment parses as a graph on its own.
    const GraphData part = parseGraph(text, "fragment", "/", testRegistry());
    ASSERT_EQ(part.nodes.size(), 2u);
    EXPECT_TRUE(part.findNode("a1") && part.findNode("a2"));
    const std::vector<Connection> cs = part.connections();
    ASSERT_EQ(cs.size(), 1u);  // other → a1.b and src → a1.a cross the selection's border
    EXPECT_EQ(cs[0].from.str(), "a1.envmap");
    EXPECT_EQ(cs[0].to.str(), "a2.a");
    EXPECT_EQ(std::get<double>(part.findNode("a1")->param("gain").constant()), 2.5);
    EXPECT_EQ(part.findNode("a2")->position, glm::dvec2(400, 0));
}

TEST(GraphClipboard, PasteIntoAnEmptyGraphKeepsIdsParamsAndConnections) {
    const Graph src = chain();
    Graph g(testRegistry());
    const std::vector<std::string> ids = pasteFragment(g, copyFragment(src.data(), {"src", "a1", "a2"}), {10, 20});
    EXPECT_EQ(ids, (std::vector<std::string>{"src", "a1", "a2"}));
    EXPECT_EQ(g.data().nodes.size(), 3u);
    EXPECT_EQ(g.data().sourceOf({"a1", "a"})->str(), "src.envmap");
    EXPECT_EQ(g.data().sourceOf({"a2", "a"})->str(), "a1.envmap");
    EXPECT_EQ(g.data().sourceOf({"a1", "b"}), nullptr);
    EXPECT_EQ(std::get<double>(g.data().findNode("a1")->param("gain").constant()), 2.5);
    EXPECT_EQ(g.data().findNode("a2")->position, glm::dvec2(410, 20));
}

TEST(GraphClipboard, PasteIntoTheSameGraphRenamesAndReconnectsTheCopies) {
    Graph g = chain();
    const std::string text = copyFragment(g.data(), {"a1", "a2"});
    const std::vector<std::string> ids = pasteFragment(g, text, {0, 150});
    EXPECT_EQ(ids, (std::vector<std::string>{"a3", "a4"}));  // a1 → a3 (a2 is taken), a2 → a4
    EXPECT_EQ(g.data().nodes.size(), 6u);
    EXPECT_EQ(g.data().sourceOf({"a4", "a"})->str(), "a3.envmap");
    EXPECT_EQ(g.data().sourceOf({"a3", "a"}), nullptr);  // its feed was outside the copy
    // The originals are untouched.
    EXPECT_EQ(g.data().sourceOf({"a2", "a"})->str(), "a1.envmap");
    EXPECT_EQ(g.data().sourceOf({"a1", "a"})->str(), "src.envmap");
    EXPECT_EQ(g.data().findNode("a3")->position, glm::dvec2(200, 150));
    // Pasting the same text again gives yet other ids.
    EXPECT_EQ(pasteFragment(g, text, {0, 300}), (std::vector<std::string>{"a5", "a6"}));
}

TEST(GraphClipboard, UniqueIdsStepTheTrailingNumber) {
    Graph g(testRegistry());
    g.addNode("test.Const", "blur1");
    g.addNode("test.Const", "merge");
    EXPECT_EQ(uniqueNodeId(g.data(), "free"), "free");
    EXPECT_EQ(uniqueNodeId(g.data(), "blur1"), "blur2");
    EXPECT_EQ(uniqueNodeId(g.data(), "blur1", {"blur2"}), "blur3");
    EXPECT_EQ(uniqueNodeId(g.data(), "merge"), "merge1");
}

TEST(GraphClipboard, RelativePathsAreAbsoluteInTheFragment) {
    Graph g(testRegistry());
    g.setBaseDir("/shots/s1");
    g.addNode("test.AllParams", "p");
    g.setParam("p", "p", std::string("maps/sky.exr"));
    const std::string text = copyFragment(g.data(), {"p"});
    EXPECT_NE(text.find("/shots/s1/maps/sky.exr"), std::string::npos) << text;
    Graph other(testRegistry());
    other.setBaseDir("/elsewhere");
    pasteFragment(other, text, {0, 0});
    EXPECT_EQ(std::get<std::string>(other.data().findNode("p")->param("p").constant()), "/shots/s1/maps/sky.exr");
}

TEST(GraphClipboard, MalformedFragmentsAreRefusedAndChangeNothing) {
    Graph g = chain();
    const uint64_t before = g.revision();
    const std::string good = copyFragment(g.data(), {"a1"});
    std::string unknownParam = good;
    unknownParam.replace(unknownParam.find("\"gain\""), 6, "\"gian\"");
    for (const std::string& bad : {std::string("hello, world"), std::string("{\"format\": \"something-else\"}"),
                                   std::string("[1, 2"), unknownParam}) {
        try {
            pasteFragment(g, bad, {0, 0});
            ADD_FAILURE() << "accepted: " << bad;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("clipboard"), std::string::npos) << e.what();
        }
        EXPECT_EQ(g.revision(), before);
        EXPECT_EQ(g.data().nodes.size(), 4u);
    }
}

TEST(GraphClipboard, APasteIsOneUndoStep) {
    Graph g = chain();
    UndoHistory h(g);
    const auto before = g.snapshot();
    pasteFragment(g, copyFragment(g.data(), {"src", "a1", "a2"}), {0, 200});
    h.closeStep();
    const std::string after = graphToText(g.data(), "/");
    ASSERT_TRUE(h.undo());
    EXPECT_EQ(graphToText(g.data(), "/"), graphToText(*before, "/"));
    ASSERT_TRUE(h.redo());
    EXPECT_EQ(graphToText(g.data(), "/"), after);
}

}  // namespace
}  // namespace envy::nodes
