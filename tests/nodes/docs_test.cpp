// docs/graph-format.md and docs/graph.schema.json against the code: the example loads, and
// every built-in node type and parameter is documented and described by the schema exactly.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include "nodes/graph_file.h"
#include "nodes/param_json.h"

namespace envy::nodes {
namespace {

using nlohmann::json;

std::string readDoc(const std::string& name) {
    std::ifstream in(std::string(ENVY_SOURCE_DIR) + "/docs/" + name, std::ios::binary);
    EXPECT_TRUE(in) << name;
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(GraphFormatDoc, TheExampleLoadsAndSavesBackAsWritten) {
    const std::string doc = readDoc("graph-format.md");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(doc, m, std::regex("```json\n([\\s\\S]*?)```")));
    const std::string example = m[1];
    const GraphData g = parseGraph(example, "graph-format.md", "/docs");
    EXPECT_EQ(g.nodes.size(), 7u);
    EXPECT_EQ(g.frames, (FrameRange{1, 48}));
    // The example is written as a save writes it.
    EXPECT_EQ(graphToText(g, "/docs"), example);
}

TEST(GraphFormatDoc, DocumentsEveryTypeAndParameter) {
    const std::string doc = readDoc("graph-format.md");
    for (const NodeType* t : builtinNodeRegistry().types()) {
        const size_t at = doc.find("`" + t->id + "`");
        ASSERT_NE(at, std::string::npos) << t->id;
        const size_t heading = doc.rfind("\n### ", at);
        ASSERT_NE(heading, std::string::npos) << t->id;
        const size_t end = doc.find("\n### ", at);
        const std::string section = doc.substr(heading, end == std::string::npos ? std::string::npos : end - heading);
        for (const ParamSpec& p : t->params) EXPECT_NE(section.find("| `" + p.name + "` |"), std::string::npos) << t->id << "." << p.name;
    }
}

TEST(GraphSchema, DescribesEveryParameterAsDeclared) {
    const json schema = json::parse(readDoc("graph.schema.json"));
    EXPECT_EQ(schema["properties"]["version"]["const"], kGraphVersion);
    const json& defs = schema["$defs"];
    size_t typed = 0;
    for (const NodeType* t : builtinNodeRegistry().types()) {
        SCOPED_TRACE(t->id);
        ASSERT_TRUE(defs.contains("params." + t->id));
        const json& props = defs["params." + t->id]["properties"];
        const json& keys = defs["keys." + t->id]["properties"];
        EXPECT_EQ(props.size(), t->params.size());
        size_t keyframeable = 0;
        for (const ParamSpec& p : t->params) {
            SCOPED_TRACE(p.name);
            ASSERT_TRUE(props.contains(p.name));
            const json& s = props[p.name];
            EXPECT_EQ(s["x-envy-type"], std::string(paramTypeName(p.type)));
            EXPECT_EQ(s["default"], paramToJson(p, p.defaultValue));
            if (p.type == ParamType::Float || p.type == ParamType::Int) {
                EXPECT_EQ(s["minimum"].get<double>(), p.min);
                EXPECT_EQ(s["maximum"].get<double>(), p.max);
            }
            if (p.type == ParamType::Enum) EXPECT_EQ(s["enum"], json(p.choices));
            EXPECT_EQ(keys.contains(p.name), p.keyframeable());
            keyframeable += p.keyframeable();
        }
        EXPECT_EQ(keys.size(), keyframeable);
        ++typed;
    }
    // One if/then clause per type, and no clause for a type that does not exist.
    EXPECT_EQ(defs["node"]["allOf"].size(), typed);
}

}  // namespace
}  // namespace envy::nodes
