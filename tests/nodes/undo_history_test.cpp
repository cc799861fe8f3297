// Undo and redo of graph edits: one step per closeStep(), compound mutations undone whole,
// a new change dropping the redo steps, and a replaced content starting a new history.
#include "nodes/undo_history.h"

#include <gtest/gtest.h>

#include "nodes/graph_file.h"
#include "test_types.h"

namespace envy::nodes {
namespace {

using testing::testRegistry;

double gainOf(const Graph& g, const char* node) {
    return std::get<double>(g.data().findNode(node)->param("gain").constant());
}

TEST(UndoHistory, EachClosedStepUndoesAndRedoesWhole) {
    Graph g(testRegistry());
    UndoHistory h(g);
    EXPECT_FALSE(h.canUndo());
    EXPECT_FALSE(h.undo());

    // Step 1: two nodes and a connection, one user action.
    g.addNode("test.Const", "src");
    g.addNode("test.Add", "add");
    g.connect({"src", "envmap"}, {"add", "a"});
    h.closeStep();
    // Step 2: a parameter.
    g.setParam("add", "gain", 3.0);
    h.closeStep();
    h.closeStep();  // nothing changed: no empty step
    EXPECT_EQ(h.undoCount(), 2u);

    ASSERT_TRUE(h.undo());
    EXPECT_EQ(gainOf(g, "add"), 1.0);
    EXPECT_EQ(g.data().connections().size(), 1u);
    ASSERT_TRUE(h.undo());
    EXPECT_TRUE(g.data().nodes.empty());
    EXPECT_FALSE(h.undo());

    ASSERT_TRUE(h.redo());
    EXPECT_EQ(g.data().nodes.size(), 2u);
    EXPECT_EQ(g.data().sourceOf({"add", "a"})->str(), "src.envmap");
    ASSERT_TRUE(h.redo());
    EXPECT_EQ(gainOf(g, "add"), 3.0);
    EXPECT_FALSE(h.redo());
}

TEST(UndoHistory, RemovingANodeWithItsConnectionsIsOneStep) {
    Graph g(testRegistry());
    g.addNode("test.Const", "src");
    g.addNode("test.Add", "a1");
    g.addNode("test.Add", "a2");
    g.connect({"src", "envmap"}, {"a1", "a"});
    g.connect({"a1", "envmap"}, {"a2", "a"});
    UndoHistory h(g);
    g.removeNode("a1");  // two connectionRemoved, then nodeRemoved
    h.closeStep();
    EXPECT_EQ(h.undoCount(), 1u);
    ASSERT_TRUE(h.undo());
    EXPECT_EQ(g.data().nodes.size(), 3u);
    EXPECT_EQ(g.data().connections().size(), 2u);
}

TEST(UndoHistory, AnOpenStepIsUndoneAndANewChangeDropsTheRedoSteps) {
    Graph g(testRegistry());
    g.addNode("test.Add", "add");
    UndoHistory h(g);
    g.setParam("add", "gain", 2.0);
    h.closeStep();
    g.setParam("add", "gain", 5.0);  // not closed yet: undo closes it, then undoes it
    EXPECT_TRUE(h.canUndo());
    ASSERT_TRUE(h.undo());
    EXPECT_EQ(gainOf(g, "add"), 2.0);
    EXPECT_TRUE(h.canRedo());
    g.setParam("add", "gain", 7.0);
    h.closeStep();
    EXPECT_FALSE(h.canRedo());
    EXPECT_FALSE(h.redo());
    ASSERT_TRUE(h.undo());
    EXPECT_EQ(gainOf(g, "add"), 2.0);
}

TEST(UndoHistory, ReplacingTheContentStartsANewHistoryAndTheLimitHolds) {
    Graph g(testRegistry());
    g.addNode("test.Add", "add");
    UndoHistory h(g, 3);
    for (double v : {2.0, 3.0, 4.0, 5.0, 6.0}) {
        g.setParam("add", "gain", v);
        h.closeStep();
    }
    EXPECT_EQ(h.undoCount(), 3u);  // the oldest two went
    while (h.undo()) {
    }
    EXPECT_EQ(gainOf(g, "add"), 3.0);

    GraphData other;
    g.reset(other);  // a file was opened
    EXPECT_FALSE(h.canUndo());
    EXPECT_FALSE(h.canRedo());
}

}  // namespace
}  // namespace envy::nodes
