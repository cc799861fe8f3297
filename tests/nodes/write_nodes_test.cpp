// Validation of the writer nodes' outputs (issue 12): a Write to x.png wrote EXR bytes under a
// PNG name, and two writers of one path overwrote each other silently; both are now problems
// of the graph file, with the node ids.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nodes/graph_file.h"
#include "nodes/registry.h"

namespace envy::nodes {
namespace {

/// The problems of a graph of the built-in types with \p nodes (a JSON array body).
std::vector<std::string> problemsOf(const std::string& nodes) {
    const std::string text = R"({"format": "envylight-graph", "version": )" + std::to_string(kGraphVersion) +
                             R"(, "frames": {"start": 1, "end": 1}, "nodes": [)" + nodes + "]}";
    try {
        parseGraph(text, "g.envy", "/graphs");
    } catch (const GraphFileError& e) {
        std::vector<std::string> out;
        for (const GraphDiagnostic& d : e.diagnostics()) out.push_back(d.where + ": " + d.what);
        return out;
    }
    return {};
}

TEST(WriteNodes, AnOutputWithTheWrongExtensionIsAValidationError) {
    const auto p = problemsOf(R"({"id": "w", "type": "envy.Write", "params": {"file": "out/x.png"}})");
    ASSERT_EQ(p.size(), 1u) << testing::PrintToString(p);
    EXPECT_NE(p[0].find("/nodes/0/params/file: node 'w': parameter 'file': 'out/x.png' must end in .exr"),
              std::string::npos)
        << p[0];
    const auto q = problemsOf(R"({"id": "i", "type": "envy.WriteImage", "params": {"file": "out/x.tif"}})");
    ASSERT_EQ(q.size(), 1u) << testing::PrintToString(q);
    EXPECT_NE(q[0].find("node 'i': parameter 'file': 'out/x.tif' must end in .exr or .png"), std::string::npos)
        << q[0];
    // Extensions in any case, and frame patterns, are fine.
    EXPECT_TRUE(problemsOf(R"({"id": "w", "type": "envy.Write", "params": {"file": "out/x.####.EXR"}},
                              {"id": "i", "type": "envy.WriteImage", "params": {"file": "out/x.png"}})")
                    .empty());
}

TEST(WriteNodes, TwoWritersOfOnePathAreAValidationError) {
    const auto p = problemsOf(R"({"id": "a", "type": "envy.Write", "params": {"file": "out/env.####.exr"}},
                                 {"id": "b", "type": "envy.WriteImage", "params": {"file": "out/./env.####.exr"}})");
    ASSERT_EQ(p.size(), 1u) << testing::PrintToString(p);
    EXPECT_NE(p[0].find("/nodes/1/params/file: node 'b': writes 'out/./env.####.exr', as node 'a' does "
                        "(/nodes/0/params/file): one would overwrite the other"),
              std::string::npos)
        << p[0];
    const auto q = problemsOf(R"({"id": "a", "type": "envy.WriteLayers", "params": {"file": "out/shot"}},
                                 {"id": "b", "type": "envy.WriteLayers", "params": {"file": "out/shot"}})");
    ASSERT_EQ(q.size(), 1u) << testing::PrintToString(q);
    EXPECT_NE(q[0].find("node 'b': writes 'out/shot', as node 'a' does"), std::string::npos) << q[0];
    // Scenes share a transport cache folder: not a conflict.
    EXPECT_TRUE(problemsOf(R"({"id": "s1", "type": "envy.Scene", "params": {"cache_dir": "cache"}},
                              {"id": "s2", "type": "envy.Scene", "params": {"cache_dir": "cache"}})")
                    .empty());
}

}  // namespace
}  // namespace envy::nodes
