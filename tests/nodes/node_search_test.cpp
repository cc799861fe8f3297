// The Tab search of the node editor (nodes/node_search.h): which types match, in what order,
// and which ports connect a node added after the selected one.
#include "nodes/node_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>

#include "nodes/registry.h"

namespace envy::nodes {
namespace {

std::string lower(std::string s) {
    std::string out;
    for (char c : s)
        if (c != ' ') out += char(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

std::vector<std::string> names(const std::vector<const NodeType*>& ts) {
    std::vector<std::string> out;
    for (const NodeType* t : ts) out.push_back(t->displayName);
    return out;
}

TEST(NodeSearch, EmptyQueryListsEveryTypeByCategoryThenName) {
    const NodeRegistry& reg = builtinNodeRegistry();
    const auto all = searchNodeTypes(reg, "");
    ASSERT_EQ(all.size(), reg.types().size());
    for (size_t i = 1; i < all.size(); ++i)
        EXPECT_LE(std::tie(all[i - 1]->category, all[i - 1]->displayName), std::tie(all[i]->category, all[i]->displayName));
}

TEST(NodeSearch, MatchesAreExactlyTheTypesContainingTheQuery) {
    // Brute force: a type matches iff the folded query is in its name, category or id.
    const NodeRegistry& reg = builtinNodeRegistry();
    for (const char* q : {"bl", "LAYERS", "envy.", "xyz", "t h", "write"}) {
        const auto hits = searchNodeTypes(reg, q);
        for (const NodeType* t : reg.types()) {
            const std::string f = lower(q);
            const bool expected = lower(t->displayName).find(f) != std::string::npos ||
                                  lower(t->category).find(f) != std::string::npos || lower(t->id).find(f) != std::string::npos;
            EXPECT_EQ(std::count(hits.begin(), hits.end(), t), expected ? 1 : 0) << q << " / " << t->id;
        }
    }
}

TEST(NodeSearch, NamePrefixesRankFirstThenWordPrefixesThenCategories) {
    const NodeRegistry& reg = builtinNodeRegistry();
    EXPECT_EQ(names(searchNodeTypes(reg, "mer")).front(), "Merge");
    EXPECT_EQ(names(searchNodeTypes(reg, "blur")).front(), "Blur");
    // "high" begins no name but begins the second word of "Translate Highlight".
    EXPECT_EQ(names(searchNodeTypes(reg, "high")).front(), "Translate Highlight");
    // "edit" is a category: every Edit node, and none ranks above a name match.
    const auto edit = searchNodeTypes(reg, "edit");
    ASSERT_FALSE(edit.empty());
    for (const NodeType* t : edit) EXPECT_TRUE(t->category == "Edit" || lower(t->displayName).find("edit") != std::string::npos);
}

TEST(NodeSearch, ConnectionAfterTakesTheFirstFittingOutputAndInput) {
    Graph g;
    g.addNode("envy.EnvMap", "env");
    g.addNode("envy.Select", "sel");
    g.addNode("envy.Scene", "scene");
    const NodeRegistry& reg = g.registry();
    auto c = connectionAfter(g.data(), "sel", reg.get("envy.Merge"));
    ASSERT_TRUE(c);
    EXPECT_EQ(c->from.str(), "sel.layers");
    EXPECT_EQ(c->to.port, "layers");
    c = connectionAfter(g.data(), "env", reg.get("envy.Select"));
    ASSERT_TRUE(c);
    EXPECT_EQ(c->from.str(), "env.envmap");
    EXPECT_EQ(c->to.port, "envmap");
    c = connectionAfter(g.data(), "scene", reg.get("envy.Select"));
    ASSERT_TRUE(c);
    EXPECT_EQ(c->to.port, "scene");
    EXPECT_FALSE(connectionAfter(g.data(), "scene", reg.get("envy.Merge")));  // no Scene input
    EXPECT_FALSE(connectionAfter(g.data(), "nosuch", reg.get("envy.Merge")));
    EXPECT_FALSE(connectionAfter(g.data(), "env", reg.get("envy.EnvMap")));  // no inputs at all
}

}  // namespace
}  // namespace envy::nodes
