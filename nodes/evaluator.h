#pragma once
/// \file Pull-based, lazy, memoized, thread-safe evaluation of a graph.
///
/// evaluate(graph, node, output, frame) computes only what that output depends on. Each node
/// result is memoized under a key that hashes the node's type id, every parameter's value at
/// the frame (Path parameters as resolved file names, with the size and modification time of
/// files read and of the files they reference, ParamSpec::referencedFiles), for time-dependent
/// types the frame as far as it matters (NodeType::frameKey), and the keys of the
/// outputs feeding its inputs (OCIO's Processor::getCacheID, Natron's ImageKey). Keys are
/// computed from the graph alone, before anything runs, so a parameter change re-runs exactly
/// the nodes downstream of it, and changing a value back finds the old result. An input
/// pulled at a fixed frame (PortSpec::frameParam: Select's scene at the frame its strokes
/// were drawn on) is keyed and evaluated at that frame, so the node's result is the same at
/// every frame evaluated unless its own parameters or its other inputs change with it.
///
/// Threads: any number may evaluate at once (on the same or different snapshots). A node
/// result that one thread is computing and another needs is computed once; the second
/// waits. Cancellation: a CancelToken is checked before each node runs and reaches long
/// operations through EvalContext::progress(). Errors: a node that throws becomes a
/// NodeError naming it ("node 'select1': …"); nodes that do not depend on it still evaluate,
/// and failures are not cached (the next request tries again).
#include <atomic>
#include <cstdint>
#include <functional>
#include <future>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/util/error.h"
#include "nodes/graph.h"
#include "nodes/resources.h"
#include "nodes/value_cache.h"

namespace envy::nodes {

/// A failure of one node, naming it: what() is "node 'ID': cause".
class NodeError : public Error {
public:
    NodeError(std::string nodeId, const std::string& cause);
    const std::string& nodeId() const { return nodeId_; }

private:
    std::string nodeId_;
};

/// Set from any thread to stop the evaluations that watch it.
class CancelToken {
public:
    void cancel() { flag_.store(true, std::memory_order_relaxed); }
    void reset() { flag_.store(false, std::memory_order_relaxed); }
    bool cancelled() const { return flag_.load(std::memory_order_relaxed); }

private:
    std::atomic<bool> flag_{false};
};

struct EvalOptions {
    const CancelToken* cancel = nullptr;
    /// Progress of the node being computed (node id, fraction in [0, 1]); called on the
    /// evaluating thread, or on a worker of a node's parallel loop, never concurrently.
    std::function<void(const std::string& node, double fraction)> progress;
    /// Each node that ran, with its own time in milliseconds (not counting the upstream nodes
    /// it pulled); called on the evaluating thread after the node finished. Nodes found in
    /// the cache do not run and are not reported.
    std::function<void(const std::string& node, double milliseconds)> timing;
    /// The step a node's progress reports are now of (EvalContext::progress's name, e.g.
    /// "transport precompute"), called before the first report of each new step.
    std::function<void(const std::string& node, const std::string& step)> step;
    /// Warnings of the nodes the asked output depends on (node id, message); called on the
    /// evaluating thread. A result found in the cache (or computed by another thread) brings
    /// back the warnings its computation gave, its upstream nodes' included, so every
    /// evaluation of an output reports the same warnings, cached or not (a node's warning
    /// badge does not vanish on the second look).
    std::function<void(const std::string& node, const std::string& message)> warning;
    /// While a scene's transport is precomputed, the exact relit image of the pixels done so
    /// far, upsampled (core/transport/progressive_render.h), a few times a second; called on
    /// a worker thread, never concurrently.
    std::function<void(const std::string& node, std::shared_ptr<const ImageRgb> image)> partialImage;
};

/// Counters since construction (or clearCache()).
struct EvalStats {
    uint64_t evaluations = 0;  ///< node evaluate() calls that completed
    uint64_t hits = 0;         ///< results found in the cache
    uint64_t waits = 0;        ///< results another thread was computing, waited for
    uint64_t failures = 0;     ///< node evaluate() calls that threw (not counting cancellation)
    size_t entries = 0;        ///< results held
    size_t bytes = 0;          ///< bytes held
    size_t budget = 0;
    size_t evictions = 0;
};

class Evaluator {
public:
    static constexpr size_t kDefaultBudget = size_t(1) << 30;  ///< 1 GiB

    explicit Evaluator(size_t budgetBytes = kDefaultBudget);

    /// Output \p output of node \p node at \p frame. Throws NodeError if it or a node it
    /// depends on fails, envy::Cancelled if cancelled, envy::Error for an unknown node/port.
    ValuePtr evaluate(const GraphData& g, std::string_view node, std::string_view output, int frame,
                      const EvalOptions& opts = {});
    /// Every output of \p node (also for sinks with no outputs, such as Write).
    std::shared_ptr<const NodeOutputs> evaluateNode(const GraphData& g, std::string_view node, int frame,
                                                    const EvalOptions& opts = {});

    /// The cache key of \p node's result at \p frame (nothing is evaluated).
    uint64_t cacheKey(const GraphData& g, std::string_view node, int frame) const;
    /// Whether \p node's result at \p frame is in the cache (so evaluating it is immediate).
    bool isCached(const GraphData& g, std::string_view node, int frame) const;

    void setBudget(size_t bytes) { cache_.setBudget(bytes); }
    size_t budget() const { return cache_.budget(); }
    void clearCache();
    EvalStats stats() const;

    /// Resources shared across nodes and threads (a scene's transport per frame).
    SharedResources& resources() { return resources_; }

private:
    friend class EvalSession;
    struct InFlight {
        std::shared_future<std::shared_ptr<const NodeOutputs>> result;
        std::string nodeId;  ///< the node computing it
    };
    ValueCache cache_;
    SharedResources resources_;
    std::mutex inflightMu_;
    std::unordered_map<uint64_t, InFlight> inflight_;
    /// The warnings each cached result's computation gave, upstream ones included (under
    /// inflightMu_); only results that warned have an entry.
    using Warnings = std::vector<std::pair<std::string, std::string>>;
    std::unordered_map<uint64_t, Warnings> warningsOf_;
    std::atomic<uint64_t> evaluations_{0}, hits_{0}, waits_{0}, failures_{0};
};

}  // namespace envy::nodes
