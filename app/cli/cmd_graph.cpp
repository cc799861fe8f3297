// envylight render GRAPH.envy [--frames A-B] [--node ID]… [--out DIR] [--cache DIR]
// envylight info GRAPH.envy
//
// A graph (docs/graph-format.md) is evaluated frame by frame (§3.3: "a new environment map
// for each frame"): for every frame, each sink node asked for (by default every node without
// outputs — Write, WriteImage) is pulled through the evaluator, which computes only what it
// depends on and reuses every result whose parameters did not change between frames.
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/cli/args.h"
#include "core/util/error.h"
#include "core/util/heap_reserve.h"
#include "core/util/progress.h"
#include "nodes/evaluator.h"
#include "nodes/graph_file.h"
#include "nodes/paths.h"
#include "nodes/render_job.h"

namespace envy::cli {

using namespace envy::nodes;

namespace {

/// "3", "1-48" or "-2--1" → the inclusive range; throws on anything else.
FrameRange parseFrames(const std::string& s) {
    const auto [first, last] = parseFrameRange(s);
    return FrameRange{first, last};
}

/// The nodes rendered by default: sinks, i.e. types without outputs (Write, WriteImage,
/// WriteLayers).
bool isSink(const Node& n) { return n.type->outputs.empty(); }

std::string keyframedSummary(const ParamSpec& spec, const Param& p) {
    std::string s;
    for (const Keyframe& k : p.keys()) {
        if (!s.empty()) s += ", ";
        s += std::to_string(k.frame) + ": " + describeParamValue(k.value);
        if (&k != &p.keys().back()) s += " (" + std::string(interpName(k.interp)) + ")";
    }
    return spec.name + " [" + s + "]";
}

/// Required inputs nobody feeds: legal in a file (a graph may be unfinished), fatal when the
/// node is evaluated.
std::vector<std::string> unconnectedInputs(const GraphData& g) {
    std::vector<std::string> out;
    for (const auto& [id, n] : g.nodes)
        for (const PortSpec& in : n->type->inputs)
            if (!in.optional && !g.sourceOf(Endpoint{id, in.name}))
                out.push_back("node '" + id + "': required input '" + in.name + "' is not connected");
    return out;
}

}  // namespace

/// `render GRAPH`: see the file comment and docs/cli.md.
int runGraphRender(const std::vector<std::string>& argv) {
    Args args("render", argv, {{"--frames", 1}, {"--node", 1}, {"--out", 1}, {"--cache", 1}}, {});
    if (args.helpRequested()) {
        std::puts("usage: envylight render GRAPH.envy [--frames A-B] [--node ID]... [--out DIR] [--cache DIR]\n"
                  "Evaluates the graph's Write and WriteImage nodes (or the nodes named by --node) for each\n"
                  "frame of the range (default: the graph's \"frames\"), printing a line per frame.\n"
                  "  --frames A-B  frames to render, inclusive (A alone: one frame)\n"
                  "  --node ID     evaluate only node ID (repeatable; any node, not only writers)\n"
                  "  --out DIR     relative output paths of writer nodes land under DIR instead of\n"
                  "                the graph file's folder (absolute ones are kept)\n"
                  "  --cache DIR   transport cache folder of every Scene node (overrides cache_dir)\n"
                  "A node that fails is reported as 'GRAPH: node 'ID': …'; everything that does not\n"
                  "depend on it is still written, and the exit status is 2.");
        return 0;
    }
    args.requirePositional({"GRAPH"});
    const std::string path = args.positional()[0];
    GraphData g = loadGraph(path);
    HeapReserve::start();  // frames' new results come from touched memory, refilled between them
    const FrameRange frames = args.has("--frames") ? parseFrames(args.get("--frames")) : g.frames;

    std::vector<std::string> targets;
    if (args.has("--node")) {
        for (const std::string& id : args.getAll("--node")) {
            if (!g.findNode(id)) {
                std::vector<std::string> ids;
                for (const auto& [k, n] : g.nodes) ids.push_back(k);
                throw Error(path, "--node: no node '" + id + "'" + didYouMean(id, ids));
            }
            if (std::find(targets.begin(), targets.end(), id) == targets.end()) targets.push_back(id);
        }
    } else {
        targets = renderTargets(g);
        if (targets.empty()) throw Error(path, "the graph has no Write, WriteImage or WriteLayers node (name one with --node ID)");
    }

    // --out: relative output paths resolve against DIR instead of the graph's folder; --cache:
    // every Scene's transport cache goes to DIR (nodes/render_job.h).
    g = withRenderFolders(std::move(g), args.get("--out", ""), args.get("--cache", ""));

    // The frame loop is nodes/render_job's, shared with the GUI's Render… dialog.
    Evaluator evaluator;
    // One terminal bar per node, made on first report (map nodes keep the labels in place).
    std::map<std::string, std::pair<std::string, ProgressFn>> bars;
    RenderCallbacks callbacks;
    callbacks.progress = [&](int, const ProgressReport& r) {
        auto it = bars.find(r.node);
        if (it == bars.end()) {
            it = bars.emplace(r.node, std::make_pair(r.node, ProgressFn())).first;
            it->second.second = terminalProgress(it->second.first.c_str());
        }
        if (it->second.second) it->second.second(r.fraction);
    };
    callbacks.warning = [&](const std::string& node, const std::string& message) {
        std::fprintf(stderr, "envylight: warning: %s: node '%s': %s\n", path.c_str(), node.c_str(), message.c_str());
    };
    callbacks.error = [&](const std::string&, const std::string& message) {
        std::fprintf(stderr, "envylight: error: %s: %s\n", path.c_str(), message.c_str());
    };
    callbacks.frameDone = [&](const FrameResult& r) {
        std::printf("%s\n", describeFrame(r).c_str());
        std::fflush(stdout);
    };
    const RenderSummary summary = renderFrames(evaluator, g, RenderSettings{frames, targets}, callbacks);
    const int count = summary.frames;
    const EvalStats st = evaluator.stats();
    std::printf("rendered %d frame%s of %zu node%s in %.2f s (%llu node evaluations, %llu cache hits)\n", count,
                count == 1 ? "" : "s", targets.size(), targets.size() == 1 ? "" : "s", summary.seconds,
                (unsigned long long)st.evaluations, (unsigned long long)st.hits);
    return summary.failures ? 2 : 0;
}

/// `info GRAPH`: nodes, keyframed parameters, connections, frames and problems.
int runGraphInfo(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot read the file");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    nlohmann::json doc = parseGraphText(text, path);
    const int version = upgradeGraphJson(doc, path);
    std::vector<GraphDiagnostic> problems = validateGraphJson(doc, path, builtinNodeRegistry());
    if (version == kGraphVersion) locateDiagnostics(problems, text, path);

    std::printf("%s: envylight graph, version %d%s\n", path.c_str(), version,
                version == kGraphVersion ? "" : (" (read as version " + std::to_string(kGraphVersion) + ")").c_str());
    if (!problems.empty()) {
        // The document cannot be built; list what it says, then every problem.
        const nlohmann::json& nodes = doc.contains("nodes") && doc["nodes"].is_array() ? doc["nodes"] : nlohmann::json::array();
        std::printf("  nodes:       %zu\n", nodes.size());
        for (const auto& n : nodes) {
            const auto str = [&](const char* k) {
                return n.is_object() && n.contains(k) && n[k].is_string() ? n[k].get<std::string>() : std::string("?");
            };
            std::printf("    %-16s %s\n", str("id").c_str(), str("type").c_str());
        }
        std::printf("  problems:    %zu\n", problems.size());
        for (const GraphDiagnostic& d : problems) std::printf("    %s: %s\n", d.where.c_str(), d.what.c_str());
        throw Error(path, std::to_string(problems.size()) + " problem" + (problems.size() == 1 ? "" : "s") +
                              " (listed above); first: " + problems.front().where + ": " + problems.front().what);
    }
    const GraphData g = buildGraph(doc, builtinNodeRegistry(), folderOf(path));
    std::printf("  frames:      %d-%d (%d frame%s)\n", g.frames.start, g.frames.end, g.frames.end - g.frames.start + 1,
                g.frames.end == g.frames.start ? "" : "s");
    std::printf("  nodes:       %zu\n", g.nodes.size());
    // Upstream first, as data flows (the file and the map keep nodes by id).
    for (const std::string& id : g.dataFlowOrder()) {
        const std::shared_ptr<const Node>& n = g.nodes.find(id)->second;
        std::string keyed;
        for (size_t i = 0; i < n->type->params.size(); ++i)
            if (n->params[i].isAnimated()) keyed += (keyed.empty() ? "" : "; ") + keyframedSummary(n->type->params[i], n->params[i]);
        if (keyed.empty())
            std::printf("    %-16s %s\n", id.c_str(), n->type->id.c_str());
        else
            std::printf("    %-16s %-24s keyed: %s\n", id.c_str(), n->type->id.c_str(), keyed.c_str());
    }
    const std::vector<Connection> conns = g.connections();
    std::printf("  connections: %zu\n", conns.size());
    for (const Connection& c : conns) std::printf("    %s -> %s\n", c.from.str().c_str(), c.to.str().c_str());
    std::vector<std::string> sinks;
    for (const auto& [id, n] : g.nodes)
        if (isSink(*n)) sinks.push_back(id);
    std::string sinkText;
    for (const std::string& s : sinks) sinkText += (sinkText.empty() ? "" : ", ") + s;
    std::printf("  writes:      %s\n", sinks.empty() ? "nothing (no Write, WriteImage or WriteLayers node)" : sinkText.c_str());
    const std::vector<std::string> loose = unconnectedInputs(g);
    std::printf("  problems:    none%s\n", loose.empty() ? "" : " (the graph is unfinished:)");
    for (const std::string& l : loose) std::printf("    warning: %s\n", l.c_str());
    return 0;
}

}  // namespace envy::cli
