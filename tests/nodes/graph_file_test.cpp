// Graph files: each load stage and each validation error class, with its message;
// deterministic, byte-identical saves; atomic writes; paths relative to the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "nodes/graph_file.h"
#include "nodes/paths.h"
#include "test_types.h"

namespace envy::nodes {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::testRegistry;

/// A graph with one node of every parameter type, keys of every interpolation, two
/// connections.
const char* kFull = R"({
  // graphs are also written by hand
  "format": "envylight-graph",
  "version": 1,
  "frames": {"start": 1, "end": 48},
  "nodes": [
    {"id": "src", "type": "test.Const", "position": [-120.5, 40], "params": {"value": 2, "res": 3}},
    {"id": "all", "type": "test.AllParams", "position": [0, 0],
     "params": {"b": true, "e": "background", "c": [0.5, 1, 2],
                "d": [0, 0, -1], "p": "maps/sky.####.exr", "t": "a \"quoted\" name"},
     "keys": {
       "f": [{"frame": 1, "value": 0.25, "interp": "smooth"}, {"frame": 10, "value": 1.5}, {"frame": 20, "value": 0.1, "interp": "step"}],
       "i": [{"frame": 1, "value": 0}, {"frame": 5, "value": 10, "interp": "linear"}],
       "s": [{"frame": 1, "value": {"in": [[1, 2], [3, 4]], "out": [[5, 6]]}}, {"frame": 12, "value": {"in": [], "out": []}, "interp": "step"}],
       "r": [{"frame": 1, "value": {"quat": [1, 0, 0, 0]}}, {"frame": 5, "value": {"euler_deg": [0, 90, 0]}}]
     }},
    {"id": "sum", "type": "test.Add", "params": {"gain": 0.1}}
  ],
  "connections": [
    {"from": "src.envmap", "to": "all.envmap"},
    {"from": "all.envmap", "to": "sum.a"}
  ]
})";

GraphData parse(const std::string& text, const std::string& base = "/graphs") {
    return parseGraph(text, "g.envy", base, testRegistry());
}

/// \p message less the line and column of each located value ("g.envy:7:9: /a" →
/// "g.envy: /a"); GraphValidation.ProblemsSayLineAndColumn checks those.
std::string unlocated(const std::string& message) {
    static const std::regex located(R"(g\.envy:[0-9]+:[0-9]+: /)");
    return std::regex_replace(message, located, "g.envy: /");
}

/// The diagnostics of \p text, as "where: what" lines, unlocated.
std::vector<std::string> problems(const std::string& text) {
    try {
        parse(text);
    } catch (const GraphFileError& e) {
        std::vector<std::string> out;
        for (const GraphDiagnostic& d : e.diagnostics()) out.push_back(unlocated(d.where) + ": " + d.what);
        return out;
    } catch (const Error& e) {
        return {e.what()};
    }
    return {};
}

/// A one-problem file: kFull with \p from replaced by \p to.
std::string problemOf(const std::string& from, const std::string& to) {
    std::string text = kFull;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at == std::string::npos) return "(fixture)";
    text.replace(at, from.size(), to);
    const auto p = problems(text);
    EXPECT_EQ(p.size(), 1u) << ::testing::PrintToString(p);
    return p.empty() ? "(no problem)" : p[0];
}

TEST(GraphFile, BuildsWhatTheFileSays) {
    const GraphData g = parse(kFull);
    EXPECT_EQ(g.frames, (FrameRange{1, 48}));
    EXPECT_EQ(g.nodes.size(), 3u);
    EXPECT_EQ(g.baseDir, "/graphs");
    const Node& all = *g.findNode("all");
    EXPECT_EQ(std::get<std::string>(all.param("e").constant()), "background");
    EXPECT_EQ(std::get<glm::dvec3>(all.param("c").constant()), glm::dvec3(0.5, 1, 2));
    EXPECT_EQ(std::get<std::string>(all.param("p").constant()), "maps/sky.####.exr");  // as written
    const Param& f = all.param("f");
    ASSERT_EQ(f.keys().size(), 3u);
    EXPECT_EQ(f.keys()[0].interp, Interp::Smooth);
    EXPECT_EQ(f.keys()[1].interp, Interp::Linear);  // the default
    EXPECT_EQ(all.param("s").keys()[0].interp, Interp::Step);  // strokes default to step
    EXPECT_EQ(std::get<int>(g.findNode("src")->param("res").constant()), 3);
    EXPECT_EQ(std::get<double>(g.findNode("src")->param("value").constant()), 2.0);  // 2 read as a float
    EXPECT_EQ(std::get<double>(g.findNode("sum")->param("gain").constant()), 0.1);
    EXPECT_EQ(g.findNode("sum")->position, glm::dvec2(0.0));
    EXPECT_EQ(*g.sourceOf({"sum", "a"}), (Endpoint{"all", "envmap"}));
}

TEST(GraphFile, SyntaxErrorsGiveLineAndColumn) {
    const std::string text = "{\n  \"format\": \"envylight-graph\",\n  \"version\": 1,,\n}";
    try {
        parse(text);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), "g.envy:3:16");
        EXPECT_NE(e.what_only().find("syntax error while parsing object key"), std::string::npos) << e.what_only();
    }
}

TEST(GraphFile, DuplicateKeysAreRefused) {
    EXPECT_EQ(problems(R"({"format": "envylight-graph", "version": 1, "nodes": [{"id": "a", "type": "test.Add", "params": {"gain": 1, "gain": 2}}]})"),
              std::vector<std::string>{"g.envy: /nodes/0/params: duplicate key 'gain'"});
}

TEST(GraphFile, OtherFilesAreNotGraphs) {
    EXPECT_EQ(problems(R"({"format": "envylight-scene", "version": 1})"),
              std::vector<std::string>{"g.envy: /format: expected \"envylight-graph\", found the string \"envylight-scene\": not an envyLight graph file"});
    EXPECT_EQ(problems("[1, 2]"), std::vector<std::string>{"g.envy: /: expected an object, found an array of 2"});
}

TEST(GraphFile, NewerFilesAreRefusedSayingSo) {
    EXPECT_EQ(problems(R"({"format": "envylight-graph", "version": 7, "nodes": []})"),
              std::vector<std::string>{"g.envy: /version: graph format version 7 was written by a newer envyLight; this one reads "
                                       "versions up to 2 (please upgrade envyLight)"});
    EXPECT_EQ(problems(R"({"format": "envylight-graph", "version": 0, "nodes": []})"),
              std::vector<std::string>{"g.envy: /version: graph format version 0 does not exist (the first is 1)"});
}

TEST(GraphFile, MigrationsRunOneStepPerVersion) {
    // The real list has one step per version before the current one.
    ASSERT_EQ(graphMigrations().size(), size_t(kGraphVersion - 1));
    for (int v = 1; v < kGraphVersion; ++v) EXPECT_EQ(graphMigrations()[size_t(v - 1)].from, v);
    // The mechanism, with synthetic steps: 1→2 renames parameter "gain" to "factor", 2→3
    // adds frames.
    const std::vector<GraphMigration> steps = {
        {2, "frames became required", [](json& d) { d["frames"] = {{"start", 1}, {"end", 1}}; }},
        {1, "gain renamed factor",
         [](json& d) {
             for (json& n : d["nodes"])
                 if (n.contains("params") && n["params"].contains("gain")) {
                     n["params"]["factor"] = n["params"]["gain"];
                     n["params"].erase("gain");
                 }
         }},
    };
    json doc = parseGraphText(R"({"format": "envylight-graph", "version": 1, "nodes": [{"id": "a", "type": "test.Add", "params": {"gain": 3}}]})", "old.envy");
    EXPECT_EQ(upgradeGraphJson(doc, "old.envy", steps, 3), 1);
    EXPECT_EQ(doc["version"], 3);
    EXPECT_EQ(doc["nodes"][0]["params"], (json{{"factor", 3}}));
    EXPECT_EQ(doc["frames"]["end"], 1);
    // A current document passes through untouched.
    json current = doc;
    EXPECT_EQ(upgradeGraphJson(current, "old.envy", steps, 3), 3);
    EXPECT_EQ(current, doc);
    // A gap in the chain is an error, not a silent skip.
    json again = parseGraphText(R"({"format": "envylight-graph", "version": 1, "nodes": []})", "old.envy");
    try {
        upgradeGraphJson(again, "old.envy", {steps[0]}, 3);
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "old.envy: /version: no upgrade from graph format version 1");
    }
}

TEST(GraphValidation, UnknownNodeType) {
    EXPECT_EQ(problemOf("\"type\": \"test.Add\"", "\"type\": \"test.Ad\""),
              "g.envy: /nodes/2/type: node 'sum': unknown node type 'test.Ad' (did you mean 'test.Add'?)");
}

// Issue 12: the one frame-range check (core/util/frames.h) is the graph file's too.
TEST(GraphValidation, FramesBeyondTheLimitsAreRefused) {
    EXPECT_EQ(problemOf("\"end\": 48", "\"end\": 2147483647"),
              "g.envy: /frames/end: frame 2147483647 is out of range (frames are between -100000000 and 100000000)");
    EXPECT_EQ(problemOf("\"start\": 1, \"end\": 48", "\"start\": -100000001, \"end\": 48"),
              "g.envy: /frames/start: frame -100000001 is out of range (frames are between -100000000 and 100000000)");
    EXPECT_EQ(problemOf("\"end\": 48", "\"end\": 48.5"), "g.envy: /frames/end: expected an integer frame, found the number 48.5");
}

TEST(GraphValidation, ProblemsSayLineAndColumn) {
    // Two problems in kFull (whose first line is a comment): each is located at its value,
    // counted here from the text independently of the loader.
    std::string text = kFull;
    text.replace(text.find("\"test.Add\""), 10, "\"test.Ad\"");
    text.replace(text.find("\"res\": 3"), 8, "\"res\": 3.5");
    auto where = [&](const std::string& needle, size_t skip) {
        const size_t at = text.find(needle) + skip;
        const size_t line = 1 + size_t(std::count(text.begin(), text.begin() + long(at), '\n'));
        const size_t col = at - text.rfind('\n', at);
        return "g.envy:" + std::to_string(line) + ":" + std::to_string(col);
    };
    try {
        parse(text);
        FAIL() << "no problems";
    } catch (const GraphFileError& e) {
        ASSERT_EQ(e.diagnostics().size(), 2u) << e.what();
        std::set<std::string> got;
        for (const GraphDiagnostic& d : e.diagnostics()) got.insert(d.where);
        EXPECT_EQ(got, (std::set<std::string>{where("\"test.Ad\"", 0) + ": /nodes/2/type",
                                              where("\"res\": 3.5", 7) + ": /nodes/0/params/res"}))
            << e.what();
    }
}

TEST(GraphValidation, UnknownParameterWithDidYouMean) {
    EXPECT_EQ(problemOf("\"gain\": 0.1", "\"gian\": 0.1"),
              "g.envy: /nodes/2/params/gian: node 'sum': unknown parameter 'gian' of test.Add (did you mean 'gain'?)");
    EXPECT_EQ(problemOf("\"gain\": 0.1", "\"volume\": 0.1"), "g.envy: /nodes/2/params/volume: node 'sum': unknown parameter 'volume' of test.Add");
}

TEST(GraphValidation, UnknownKeys) {
    EXPECT_EQ(problemOf("\"id\": \"sum\",", "\"id\": \"sum\", \"postion\": [0, 0],"),
              "g.envy: /nodes/2/postion: node 'sum': unknown key 'postion' (did you mean 'position'?)");
    EXPECT_EQ(problemOf("\"version\": 1,", "\"version\": 1, \"node\": [],"),
              "g.envy: /node: unknown key 'node' (did you mean 'nodes'?)");
}

TEST(GraphValidation, WrongTypes) {
    EXPECT_EQ(problemOf("\"gain\": 0.1", "\"gain\": \"0.1\""),
              "g.envy: /nodes/2/params/gain: node 'sum': parameter 'gain': expected a number, found the string \"0.1\"");
    EXPECT_EQ(problemOf("\"res\": 3", "\"res\": 3.5"),
              "g.envy: /nodes/0/params/res: node 'src': parameter 'res': expected an integer, found the number 3.5");
    EXPECT_EQ(problemOf("\"c\": [0.5, 1, 2]", "\"c\": [0.5, 1]"),
              "g.envy: /nodes/1/params/c: node 'all': parameter 'c': expected an array of three numbers, found an array of 2");
    EXPECT_EQ(problemOf("{\"euler_deg\": [0, 90, 0]}", "{\"euler\": [0, 90, 0]}"),
              "g.envy: /nodes/1/keys/r/1/value: node 'all': parameter 'r': expected {\"euler_deg\": [x, y, z]} or {\"quat\": [w, x, y, z]}, "
              "found an object");
    EXPECT_EQ(problemOf("\"b\": true", "\"b\": 1"), "g.envy: /nodes/1/params/b: node 'all': parameter 'b': expected true or false, found the number 1");
}

TEST(GraphValidation, OutOfRangeValues) {
    EXPECT_EQ(problemOf("\"res\": 3", "\"res\": 300"), "g.envy: /nodes/0/params/res: node 'src': parameter 'res': 300 is out of range [1, 64]");
    EXPECT_EQ(problemOf("\"value\": 1.5}", "\"value\": 2.5}"),
              "g.envy: /nodes/1/keys/f/1/value: node 'all': parameter 'f': 2.5 is out of range [0, 2]");
    EXPECT_EQ(problemOf("\"e\": \"background\"", "\"e\": \"back\""),
              "g.envy: /nodes/1/params/e: node 'all': parameter 'e': 'back' is not one of: foreground, background");
}

TEST(GraphValidation, BadKeyframes) {
    EXPECT_EQ(problemOf("\"keys\": {", "\"keys\": {\"b\": [{\"frame\": 1, \"value\": true}],"),
              "g.envy: /nodes/1/keys/b: node 'all': parameter 'b' (bool) cannot be keyframed");
    EXPECT_EQ(problemOf("{\"frame\": 10, \"value\": 1.5}", "{\"frame\": 0, \"value\": 1.5}"),
              "g.envy: /nodes/1/keys/f/1/frame: node 'all': keys must be in increasing frame order (frame 0 after frame 1)");
    EXPECT_EQ(problemOf("\"interp\": \"smooth\"", "\"interp\": \"cubic\""),
              "g.envy: /nodes/1/keys/f/0/interp: node 'all': expected \"linear\", \"smooth\" or \"step\", found the string \"cubic\"");
    EXPECT_EQ(problemOf("\"out\": []}, \"interp\": \"step\"", "\"out\": []}, \"interp\": \"linear\""),
              "g.envy: /nodes/1/keys/s/1/interp: node 'all': strokes are keyed per frame and hold until the next key: only \"step\" applies");
    EXPECT_EQ(problemOf("\"b\": true,", "\"b\": true, \"f\": 1,"),
              "g.envy: /nodes/1/keys/f: node 'all': parameter 'f' is both constant (in \"params\") and keyframed");
}

TEST(GraphValidation, DuplicateNodeIds) {
    EXPECT_EQ(problemOf("{\"id\": \"sum\"", "{\"id\": \"src\", \"type\": \"test.Add\"},\n    {\"id\": \"sum\""),
              "g.envy: /nodes/2/id: node 'src': duplicate node id (first used at /nodes/0)");
}

TEST(GraphValidation, DanglingConnections) {
    EXPECT_EQ(problemOf("\"to\": \"sum.a\"", "\"to\": \"summ.a\""), "g.envy: /connections/1/to: dangling connection: no node 'summ' (did you mean 'sum'?)");
    EXPECT_EQ(problemOf("\"to\": \"sum.a\"", "\"to\": \"sum.c\""), "g.envy: /connections/1/to: node 'sum': dangling connection: test.Add has no input 'c'");
    EXPECT_EQ(problemOf("\"from\": \"all.envmap\"", "\"from\": \"sum.a\""),
              "g.envy: /connections/1/from: node 'sum': dangling connection: test.Add has no output 'a' ('a' is an input)");
    EXPECT_EQ(problemOf("\"to\": \"sum.a\"", "\"to\": \"sum\""), "g.envy: /connections/1/to: expected \"node.port\", found the string \"sum\"");
}

TEST(GraphValidation, DuplicateConnections) {
    EXPECT_EQ(problemOf("{\"from\": \"all.envmap\", \"to\": \"sum.a\"}",
                        "{\"from\": \"all.envmap\", \"to\": \"sum.a\"}, {\"from\": \"all.envmap\", \"to\": \"sum.a\"}"),
              "g.envy: /connections/2: node 'sum': duplicate connection 'all.envmap' → 'sum.a' (also at /connections/1)");
    EXPECT_EQ(problemOf("{\"from\": \"all.envmap\", \"to\": \"sum.a\"}",
                        "{\"from\": \"all.envmap\", \"to\": \"sum.a\"}, {\"from\": \"src.envmap\", \"to\": \"sum.a\"}"),
              "g.envy: /connections/2: node 'sum': input 'sum.a' is already connected (from 'all.envmap' at /connections/1); "
              "an input takes one connection");
}

TEST(GraphValidation, TypeMismatchedPorts) {
    EXPECT_EQ(problems(R"({"format": "envylight-graph", "version": 1,
        "nodes": [{"id": "src", "type": "test.Const"}, {"id": "m", "type": "envy.Merge"}],
        "connections": [{"from": "src.envmap", "to": "m.layers"}]})"),
              std::vector<std::string>{"g.envy: /connections/0: node 'm': type mismatch: 'src.envmap' carries EnvMap but 'm.layers' takes Layers"});
}

TEST(GraphValidation, Cycles) {
    EXPECT_EQ(problemOf("{\"from\": \"src.envmap\", \"to\": \"all.envmap\"}", "{\"from\": \"sum.envmap\", \"to\": \"all.envmap\"}"),
              "g.envy: /connections/0: node 'all': the connections form a cycle: 'all' → 'sum' → 'all'");
}

TEST(GraphValidation, EveryProblemIsReportedAtOnce) {
    std::string text = kFull;
    text.replace(text.find("\"gain\": 0.1"), 11, "\"gian\": 0.1");
    text.replace(text.find("\"res\": 3"), 8, "\"res\": 0");
    text.replace(text.find("\"to\": \"sum.a\""), 13, "\"to\": \"sum.q\"");
    const auto p = problems(text);
    ASSERT_EQ(p.size(), 3u);
    try {
        parse(text);
    } catch (const GraphFileError& e) {
        EXPECT_EQ(unlocated(e.where()), "g.envy: /nodes/0/params/res");
        EXPECT_EQ(unlocated(e.what()), p[0] + "\n" + p[1] + "\n" + p[2]);
    }
}

class TempDir {
public:
    TempDir() : path_(fs::temp_directory_path() / ("envy-graph-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++))) {
        fs::create_directories(path_);
    }
    ~TempDir() { fs::remove_all(path_); }
    std::string operator/(const std::string& name) const { return (path_ / name).string(); }
    const fs::path& path() const { return path_; }

private:
    static int& counter() {
        static int c = 0;
        return c;
    }
    fs::path path_;
};

std::string readFile(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(GraphSave, SaveLoadSaveIsByteIdentical) {
    TempDir dir;
    const GraphData g = parse(kFull, dir.path().string());
    saveGraph(g, dir / "a.envy");
    const GraphData back = loadGraph(dir / "a.envy", testRegistry());
    saveGraph(back, dir / "b.envy");
    const std::string a = readFile(dir / "a.envy"), b = readFile(dir / "b.envy");
    EXPECT_EQ(a, b);
    // The loaded graph is the one saved.
    for (const auto& [id, n] : g.nodes) {
        const Node* m = back.findNode(id);
        ASSERT_TRUE(m) << id;
        EXPECT_EQ(n->params, m->params) << id;
        EXPECT_EQ(n->position, m->position) << id;
    }
    EXPECT_EQ(g.inputs, back.inputs);
    EXPECT_EQ(g.frames, back.frames);
    // Defaults are omitted, keys kept, short values on one line.
    EXPECT_EQ(a.find("\"t\": \"hello\""), std::string::npos);
    EXPECT_NE(a.find("{\"frame\": 10, \"value\": 1.5, \"interp\": \"linear\"}"), std::string::npos) << a;
    EXPECT_NE(a.find("{\"frame\": 5, \"value\": {\"euler_deg\": [0.0, 90.0, 0.0]}, \"interp\": \"linear\"}"), std::string::npos) << a;
    EXPECT_NE(a.find("{\"from\": \"src.envmap\", \"to\": \"all.envmap\"}"), std::string::npos) << a;
}

TEST(GraphSave, GraphsMadeInCodeSaveDeterministically) {
    Graph g(testRegistry());
    g.addNode("test.Const", "z");
    g.addNode("test.Add", "a");
    g.connect({"z", "envmap"}, {"a", "a"});
    g.setParam("a", "gain", 1.0 / 3.0);
    const std::string once = graphToText(g.data(), "/x");
    const std::string twice = graphToText(parse(once, "/x"), "/x");
    EXPECT_EQ(once, twice);
    EXPECT_NE(once.find("\"gain\": 0.3333333333333333"), std::string::npos) << once;  // shortest round-trip digits
}

TEST(GraphSave, PathsAreWrittenRelativeToTheFile) {
    TempDir dir;
    fs::create_directories(dir.path() / "graphs" / "sub");
    const GraphData g = parse(kFull, (dir.path() / "graphs").string());
    saveGraph(g, dir / "graphs/sub/moved.envy");
    const std::string text = readFile(dir / "graphs/sub/moved.envy");
    EXPECT_NE(text.find("\"p\": \"../maps/sky.####.exr\""), std::string::npos) << text;
    // Both resolve to the same file.
    const GraphData moved = loadGraph(dir / "graphs/sub/moved.envy", testRegistry());
    auto resolved = [](const GraphData& d) {
        return resolvePath(d.baseDir, std::get<std::string>(d.findNode("all")->param("p").constant()));
    };
    EXPECT_EQ(resolved(moved), resolved(g));
    EXPECT_EQ(resolved(g), (dir.path() / "graphs/maps/sky.####.exr").string());
}

TEST(GraphSave, SavesAreAtomic) {
    TempDir dir;
    const GraphData g = parse(kFull, dir.path().string());
    {
        std::ofstream(dir / "g.envy") << "old";
    }
    saveGraph(g, dir / "g.envy");
    EXPECT_EQ(readFile(dir / "g.envy"), graphToText(g, dir.path().string()));
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir.path())) files += e.is_regular_file();
    EXPECT_EQ(files, 1u);  // no temporary left behind
    EXPECT_THROW(saveGraph(g, dir / "missing/g.envy"), Error);
}

TEST(GraphLoad, MissingFilesSaySo) {
    try {
        loadGraph("/nonexistent/x.envy");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/x.envy: cannot open graph file");
    }
}

}  // namespace
}  // namespace envy::nodes
