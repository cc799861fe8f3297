#pragma once
/// \file A render over a frame range: the frame loop of `envylight render GRAPH` (docs/cli.md)
/// and of the GUI's Render… dialog (docs/gui.md), one function for both.
///
/// For each frame of the range, each target node (by default every sink: Write, WriteImage,
/// WriteLayers) is pulled through the evaluator, which computes only what it depends on and
/// reuses every result whose parameters did not change between frames (§3.3: "a new
/// environment map for each frame"). A node that fails is reported once per distinct
/// message; everything that does not depend on it is still written.
///
/// RenderJob runs the same loop on a thread of its own, over a snapshot of the graph taken
/// when it starts (later edits do not change what it writes), on an evaluator it may share
/// with the GUI's preview: the evaluator is thread-safe, a result one of them is computing
/// the other waits for rather than computing twice (the scene's transport among them), and
/// each has its own CancelToken.
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "nodes/evaluator.h"
#include "nodes/graph.h"
#include "nodes/progress_monitor.h"

namespace envy::nodes {

struct RenderSettings {
    FrameRange frames;                 ///< inclusive
    std::vector<std::string> targets;  ///< nodes to evaluate; empty: renderTargets(graph)
};

/// The nodes rendered by default: sinks, i.e. types without outputs.
std::vector<std::string> renderTargets(const GraphData& g);
/// \p g with relative output paths of writers under \p outDir and every Scene's cache_dir
/// set to \p cacheDir (each ignored when ""; both made absolute), so that the graph's
/// baseDir, which input files resolve against, stays as it is.
GraphData withRenderFolders(GraphData g, const std::string& outDir, const std::string& cacheDir);
/// The files node \p n writes at \p frame: its Output paths, frame-expanded and resolved.
std::vector<std::string> outputFiles(const GraphData& g, const Node& n, int frame);

/// What one frame did.
struct FrameResult {
    int frame = 0;
    int index = 0, count = 0;  ///< 1-based position in the range, and its length
    double seconds = 0;
    std::vector<std::string> wrote;   ///< files written
    std::vector<std::string> failed;  ///< target nodes that failed
};
/// "frame 3 (3/4) in 0.52 s: wrote a.exr, b.png; failed: w2" — the line the CLI prints.
std::string describeFrame(const FrameResult& r);

/// Called on the rendering thread.
struct RenderCallbacks {
    std::function<void(const FrameResult&)> frameDone;
    /// A failure, once per distinct message: the failing node and "node 'ID': cause".
    std::function<void(const std::string& node, const std::string& message)> error;
    /// A node's warning, once per distinct (node, message).
    std::function<void(const std::string& node, const std::string& message)> warning;
    /// Progress of a long step of a node (ProgressReport) at \p frame.
    std::function<void(int frame, const ProgressReport& report)> progress;
};

struct RenderSummary {
    int frames = 0;     ///< frames finished
    int failures = 0;   ///< target evaluations that failed
    bool cancelled = false;
    double seconds = 0;
};

/// Renders \p settings.frames of \p g's targets. Throws envy::Error for an unknown target;
/// a cancel through \p cancel ends the loop after what is running (summary.cancelled).
RenderSummary renderFrames(Evaluator& evaluator, const GraphData& g, const RenderSettings& settings,
                           const RenderCallbacks& callbacks, const CancelToken* cancel = nullptr);

/// renderFrames on a thread of its own (see the file comment).
class RenderJob {
public:
    /// Starts at once; \p evaluator outlives the job. \p done runs last, on the job's thread.
    RenderJob(Evaluator& evaluator, std::shared_ptr<const GraphData> graph, RenderSettings settings,
              RenderCallbacks callbacks, std::function<void(const RenderSummary&, const std::string& error)> done = {});
    /// Cancels and joins.
    ~RenderJob();
    RenderJob(const RenderJob&) = delete;
    RenderJob& operator=(const RenderJob&) = delete;

    void cancel() { token_.cancel(); }
    bool finished() const { return finished_.load(); }
    /// Blocks until the job ends.
    void wait();
    /// What it did (meaningful once finished()); error: why it could not start ("" if it ran).
    const RenderSummary& summary() const { return summary_; }
    const std::string& error() const { return error_; }

private:
    CancelToken token_;
    RenderSummary summary_;
    std::string error_;
    std::atomic<bool> finished_{false};
    std::thread thread_;
};

}  // namespace envy::nodes
