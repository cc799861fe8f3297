#pragma once
/// \file Keeps one preview of a graph up to date while a user edits it: the piece of the
/// GUI that needs no Qt (the viewer of Nuke or Natron, less the widget).
///
/// Each request names a snapshot of the graph (Graph::snapshot(), cheap: nodes are shared),
/// the node output to show and the frame. The session evaluates on its own worker thread, so
/// the GUI thread never waits. Requests that arrive while one runs replace each other, so
/// only the newest is evaluated next (dragging a slider does not queue a backlog), and the
/// running one is cancelled when it has become stale: when the new request's result has
/// another cache key (Evaluator::cacheKey), so an edit elsewhere in the graph does not
/// interrupt it.
///
/// Results come through the callback on the worker thread, tagged with the request they
/// answer; the GUI posts them to its own thread and drops those older than what it shows.
/// A failing node gives a result with its error and node id, and the session goes on.
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "nodes/evaluator.h"
#include "nodes/progress_monitor.h"

namespace envy::nodes {

/// What to show: one output of one node of one snapshot, at one frame.
struct PreviewRequest {
    std::shared_ptr<const GraphData> graph;
    uint64_t revision = 0;  ///< the Graph::revision() the snapshot was taken at
    std::string node;
    std::string output;
    int frame = 1;
};

struct PreviewResult {
    uint64_t revision = 0;
    std::string node, output;
    int frame = 1;
    ValuePtr value;         ///< null on failure
    std::string error;      ///< the failure's message ("" on success)
    std::string errorNode;  ///< the node that failed (may be upstream of \ref node)
    /// (node id, message) of every node the output depends on, once each, cached or not
    /// (EvalOptions::warning).
    std::vector<std::pair<std::string, std::string>> warnings;
    double milliseconds = 0;
};

class PreviewSession {
public:
    using Callback = std::function<void(const PreviewResult&)>;
    /// A report of the running evaluation, tagged with the revision of its request.
    using Progress = std::function<void(uint64_t revision, const ProgressReport& report)>;

    /// \p evaluator outlives the session; \p onResult and \p onProgress run on the worker
    /// thread (progress also on workers of a node's parallel loops, never concurrently).
    /// A partial image of the running evaluation (EvalOptions::partialImage: the scene lit
    /// exactly as far as its transport precompute has got), tagged like Progress.
    using Partial = std::function<void(uint64_t revision, const std::string& node, std::shared_ptr<const ImageRgb> image)>;

    PreviewSession(Evaluator& evaluator, Callback onResult, Progress onProgress = {}, Partial onPartial = {});
    /// Cancels what runs and joins the worker.
    ~PreviewSession();
    PreviewSession(const PreviewSession&) = delete;
    PreviewSession& operator=(const PreviewSession&) = delete;

    /// Shows \p r next: replaces a pending request, cancels a running one that \p r makes
    /// stale. Thread-safe.
    void request(PreviewRequest r);
    /// Cancels the running evaluation and drops the pending request.
    void cancel();
    /// True while a request is pending or running.
    bool busy() const;
    /// Blocks until nothing is pending or running (tests, batch use).
    void waitIdle() const;
    /// Evaluations started on the worker since construction (cached results do not count).
    uint64_t evaluationsStarted() const;
    /// Evaluations that ended cancelled (a newer request made them stale).
    uint64_t evaluationsCancelled() const;

private:
    void run();
    PreviewResult evaluate(const PreviewRequest& r, CancelToken& token);
    void deliver(const PreviewResult& result);

    Evaluator& evaluator_;
    Callback onResult_;
    Progress onProgress_;
    Partial onPartial_;
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    std::mutex deliverMutex_;  // callbacks never overlap
    std::optional<PreviewRequest> pending_;
    std::optional<PreviewRequest> running_;
    uint64_t pendingKey_ = 0, runningKey_ = 0;  // Evaluator::cacheKey of each
    std::shared_ptr<CancelToken> runningToken_;
    bool stopping_ = false;
    uint64_t started_ = 0, cancelled_ = 0;
    std::thread worker_;
};

}  // namespace envy::nodes
