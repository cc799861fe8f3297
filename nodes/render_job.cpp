#include "nodes/render_job.h"

#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include "core/edit/layers_io.h"
#include "core/util/error.h"
#include "nodes/paths.h"

namespace envy::nodes {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Replaces Path parameter \p param of node \p id with \p value (nodes are shared: copy, then swap in).
void setPathParam(GraphData& g, const std::string& id, size_t param, std::string value) {
    auto n = std::make_shared<Node>(*g.findNode(id));
    n->params[param] = Param(ParamValue(std::move(value)));
    g.nodes[id] = std::move(n);
}

std::string joined(const std::vector<std::string>& items) {
    std::string s;
    for (const std::string& i : items) s += (s.empty() ? "" : ", ") + i;
    return s;
}

}  // namespace

std::vector<std::string> renderTargets(const GraphData& g) {
    std::vector<std::string> out;
    for (const auto& [id, n] : g.nodes)
        if (n->type->outputs.empty()) out.push_back(id);
    return out;
}

GraphData withRenderFolders(GraphData g, const std::string& outDirArg, const std::string& cacheDirArg) {
    namespace fs = std::filesystem;
    const std::string outDir = outDirArg.empty() ? "" : fs::absolute(outDirArg).lexically_normal().string();
    const std::string cacheDir = cacheDirArg.empty() ? "" : fs::absolute(cacheDirArg).lexically_normal().string();
    if (outDir.empty() && cacheDir.empty()) return g;
    std::vector<std::string> ids;
    for (const auto& [id, n] : g.nodes) ids.push_back(id);
    for (const std::string& id : ids) {
        const Node& n = *g.findNode(id);
        for (size_t i = 0; i < n.type->params.size(); ++i) {
            const ParamSpec& s = n.type->params[i];
            if (s.type != ParamType::Path) continue;
            const auto* raw = std::get_if<std::string>(&n.params[i].constant());
            if (!raw) continue;
            if (!outDir.empty() && s.pathRole == PathRole::Output && !raw->empty() && fs::path(*raw).is_relative())
                setPathParam(g, id, i, (fs::path(outDir) / *raw).lexically_normal().string());
            else if (!cacheDir.empty() && s.name == "cache_dir" && n.type->id == "envy.Scene")
                setPathParam(g, id, i, cacheDir);
        }
    }
    return g;
}

std::vector<std::string> outputFiles(const GraphData& g, const Node& n, int frame) {
    std::vector<std::string> out;
    for (size_t i = 0; i < n.type->params.size(); ++i) {
        const ParamSpec& s = n.type->params[i];
        if (s.type != ParamType::Path || s.pathRole != PathRole::Output) continue;
        const auto* raw = std::get_if<std::string>(&n.params[i].constant());
        if (!raw || raw->empty()) continue;
        std::string file = resolvePath(g.baseDir, expandFramePattern(*raw, frame));
        // WriteLayers' path is a base name: its set is named by the sidecar.
        if (n.type->id == "envy.WriteLayers") file = layersFiles(layersBaseName(file)).sidecar;
        out.push_back(std::move(file));
    }
    return out;
}

std::string describeFrame(const FrameResult& r) {
    char head[96];
    std::snprintf(head, sizeof head, "frame %d (%d/%d) in %.2f s: ", r.frame, r.index, r.count, r.seconds);
    std::string s = head;
    s += r.wrote.empty() ? "wrote nothing" : "wrote " + joined(r.wrote);
    if (!r.failed.empty()) s += "; failed: " + joined(r.failed);
    return s;
}

RenderSummary renderFrames(Evaluator& evaluator, const GraphData& g, const RenderSettings& settings,
                           const RenderCallbacks& cb, const CancelToken* cancel) {
    std::vector<std::string> targets = settings.targets.empty() ? renderTargets(g) : settings.targets;
    for (const std::string& id : targets)
        if (!g.findNode(id)) throw Error(nodeWhere(id), "no such node to render");
    RenderSummary summary;
    const auto total = Clock::now();
    std::set<std::pair<std::string, std::string>> reported;  // a failing node is retried for each target; say it once
    std::mutex reportMu;
    int frame = settings.frames.start;
    std::map<std::string, std::string> steps;  // the step each node's progress is of
    EvalOptions opts;
    opts.cancel = cancel;
    opts.step = [&](const std::string& node, const std::string& step) { steps[node] = step; };
    if (cb.progress)
        opts.progress = [&](const std::string& node, double f) {
            auto it = steps.find(node);
            cb.progress(frame, ProgressReport{node, it == steps.end() ? std::string() : it->second, f});
        };
    opts.warning = [&](const std::string& node, const std::string& message) {
        std::lock_guard lock(reportMu);
        if (reported.insert({"w" + node, message}).second && cb.warning) cb.warning(node, message);
    };
    const int count = settings.frames.end - settings.frames.start + 1;
    for (; frame <= settings.frames.end; ++frame) {
        const auto start = Clock::now();
        FrameResult r;
        r.frame = frame;
        r.index = frame - settings.frames.start + 1;
        r.count = count;
        try {
            for (const std::string& id : targets) {
                try {
                    evaluator.evaluateNode(g, id, frame, opts);
                    for (const std::string& f : outputFiles(g, *g.findNode(id), frame)) r.wrote.push_back(f);
                } catch (const NodeError& e) {
                    ++summary.failures;
                    r.failed.push_back(id);
                    std::lock_guard lock(reportMu);
                    if (reported.insert({"e" + e.nodeId(), e.what()}).second && cb.error) cb.error(e.nodeId(), e.what());
                }
            }
        } catch (const Cancelled&) {
            summary.cancelled = true;
            break;
        }
        r.seconds = secondsSince(start);
        ++summary.frames;
        if (cb.frameDone) cb.frameDone(r);
    }
    summary.seconds = secondsSince(total);
    return summary;
}

RenderJob::RenderJob(Evaluator& evaluator, std::shared_ptr<const GraphData> graph, RenderSettings settings,
                     RenderCallbacks callbacks, std::function<void(const RenderSummary&, const std::string&)> done) {
    if (!graph) throw Error("render", "a render job needs a graph snapshot");
    thread_ = std::thread([this, &evaluator, graph = std::move(graph), settings = std::move(settings),
                           callbacks = std::move(callbacks), done = std::move(done)] {
        try {
            summary_ = renderFrames(evaluator, *graph, settings, callbacks, &token_);
        } catch (const std::exception& e) {
            error_ = e.what();
        }
        finished_.store(true);
        if (done) done(summary_, error_);
    });
}

RenderJob::~RenderJob() {
    cancel();
    wait();
}

void RenderJob::wait() {
    if (thread_.joinable()) thread_.join();
}

}  // namespace envy::nodes
