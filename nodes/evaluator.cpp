#include "nodes/evaluator.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "core/util/heap_reserve.h"
#include "nodes/paths.h"

namespace envy::nodes {

NodeError::NodeError(std::string nodeId, const std::string& cause) : Error(nodeWhere(nodeId), cause), nodeId_(std::move(nodeId)) {}

namespace {

/// What the key of a node at a frame covers, and the parameter values the node will see.
struct Prepared {
    const Node* node = nullptr;
    uint64_t key = 0;
    std::vector<ParamValue> params;
};

/// Size and modification time of a file read, so an edited input file changes the key.
void hashFileStamp(Hasher& h, const std::string& path) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) {
        h.str("missing");
        return;
    }
    const auto time = std::filesystem::last_write_time(path, ec);
    h.pod(uint64_t(size)).pod(int64_t(ec ? 0 : time.time_since_epoch().count()));
}

}  // namespace

/// One evaluate() call: a graph, a frame, options, and the keys prepared so far.
class EvalSession {
public:
    EvalSession(Evaluator& ev, const GraphData& g, int frame, const EvalOptions& opts, EvalSession* root = nullptr)
        : ev_(ev), g_(g), frame_(frame), opts_(opts), root_(root ? root : this) {}

    /// The session of this evaluate() call at \p frame: inputs pulled at another frame than
    /// the one evaluated (PortSpec::frameParam) are prepared and computed there, sharing the
    /// evaluator's cache, so a node pulled at frame F has the key and result it has at F.
    EvalSession& at(int frame) {
        if (frame == frame_) return *this;
        if (frame == root_->frame_) return *root_;
        auto& slot = root_->others_[frame];
        if (!slot) slot = std::make_unique<EvalSession>(ev_, g_, frame, opts_, root_);
        return *slot;
    }

    /// The frame input \p in of a node with parameters \p params is pulled at.
    int inputFrame(const NodeType& t, const PortSpec& in, const std::vector<ParamValue>& params) const {
        if (in.frameParam.empty()) return frame_;
        const int f = std::get<int>(params[size_t(t.paramIndex(in.frameParam))]);
        return f == 0 ? g_.frames.start : f;  // 0: the graph's first frame
    }
    int inputFrame(const Node& n, int index) {
        const PortSpec& in = n.type->inputs[size_t(index)];
        return in.frameParam.empty() ? frame_ : inputFrame(*n.type, in, prepare(n.id).params);
    }

    const Node& nodeOrThrow(std::string_view id) const {
        const Node* n = g_.findNode(id);
        if (!n) throw Error(nodeWhere(id), "no such node");
        return *n;
    }

    const Prepared& prepare(const std::string& id) {
        if (auto it = prepared_.find(id); it != prepared_.end()) return it->second;
        // Graphs from the model and the loader are acyclic; a GraphData built by hand may not be.
        if (!preparing_.insert(id).second) throw Error(nodeWhere(id), "the graph has a cycle through this node");
        const Node& n = nodeOrThrow(id);
        const NodeType& t = *n.type;
        Prepared p;
        p.node = &n;
        Hasher h;
        h.str("envy.node/1").str(t.id);
        p.params.reserve(t.params.size());
        for (size_t i = 0; i < t.params.size(); ++i) {
            const ParamSpec& spec = t.params[i];
            ParamValue v = sampleParam(spec, n.params[i], frame_);
            if (spec.type == ParamType::Path) {
                const std::string resolved = resolvePath(g_.baseDir, expandFramePattern(std::get<std::string>(v), frame_));
                v = resolved;
                if (spec.pathRole == PathRole::Input && !resolved.empty()) {
                    hashFileStamp(h, resolved);
                    if (spec.referencedFiles)
                        for (const std::string& f : spec.referencedFiles(resolved)) hashFileStamp(h.str(f), f);
                }
            }
            h.str(spec.name);
            hashParamValue(h, v);
            p.params.push_back(std::move(v));
        }
        if (t.timeDependent) {
            const int64_t frameKey = t.frameKey ? t.frameKey(p.params, frame_) : int64_t(frame_);
            h.str("frame").pod(frameKey);
        }
        for (const PortSpec& in : t.inputs) {
            h.str(in.name);
            if (const Endpoint* src = g_.sourceOf({id, in.name})) {
                const uint64_t upstream = at(inputFrame(t, in, p.params)).prepare(src->node).key;
                h.pod(upstream).str(src->port);
            } else {
                h.str("-");
            }
        }
        p.key = h.digest();
        preparing_.erase(id);
        return prepared_.emplace(id, std::move(p)).first->second;
    }

    bool cancelled() const { return opts_.cancel && opts_.cancel->cancelled(); }

    std::shared_ptr<const NodeOutputs> outputsOf(const std::string& id);

    ValuePtr input(const Node& n, int index) {
        const Endpoint* src = g_.sourceOf({n.id, n.type->inputs[size_t(index)].name});
        if (!src) return nullptr;
        auto outs = at(inputFrame(n, index)).outputsOf(src->node);
        const int port = nodeOrThrow(src->node).type->outputIndex(src->port);
        return (*outs)[size_t(port)];
    }

    bool connected(const Node& n, int index) const {
        return g_.sourceOf({n.id, n.type->inputs[size_t(index)].name}) != nullptr;
    }

    void progress(const std::string& id, double f) const {
        if (opts_.progress) opts_.progress(id, f);
    }
    void partialImage(const std::string& id, std::shared_ptr<const ImageRgb> image) const {
        if (opts_.partialImage) opts_.partialImage(id, std::move(image));
    }
    void stepStarted(const std::string& id, const std::string& step) const {
        if (opts_.step) opts_.step(id, step);
    }
    bool timed() const { return bool(opts_.timing); }
    void timing(const std::string& id, double ms) const { opts_.timing(id, ms); }
    /// Reports a warning and records it with every result being computed (they depend on it).
    void warn(const std::string& id, const std::string& message) {
        {
            std::lock_guard lock(root_->collectMu_);
            for (Evaluator::Warnings* w : root_->collecting_)
                if (std::find(w->begin(), w->end(), std::make_pair(id, message)) == w->end()) w->emplace_back(id, message);
        }
        if (opts_.warning) opts_.warning(id, message);
    }
    /// Reports again what the computation of the result under \p key warned.
    void replayWarnings(uint64_t key) {
        Evaluator::Warnings w;
        {
            std::lock_guard lock(ev_.inflightMu_);
            if (auto it = ev_.warningsOf_.find(key); it != ev_.warningsOf_.end()) w = it->second;
        }
        for (const auto& [id, message] : w) warn(id, message);
    }

    Evaluator& evaluator() { return ev_; }
    int frame() const { return frame_; }

private:
    std::shared_ptr<const NodeOutputs> compute(const Prepared& p);

    Evaluator& ev_;
    const GraphData& g_;
    int frame_;
    const EvalOptions& opts_;
    std::map<std::string, Prepared, std::less<>> prepared_;
    std::set<std::string> preparing_;
    EvalSession* root_;  ///< the session evaluate() made; owns the others
    std::map<int, std::unique_ptr<EvalSession>> others_;
    // The results being computed, outermost first. Only the root session's are used: a
    // node pulled at another frame runs inside its consumer's computation, so its warnings
    // belong to the consumer's result too.
    std::mutex collectMu_;
    std::vector<Evaluator::Warnings*> collecting_;
};

namespace {

class SessionHost final : public EvalHost {
public:
    SessionHost(EvalSession& s, const Node& n) : s_(s), n_(n) {}
    ValuePtr pullInput(int index) override {
        if (!s_.timed()) return s_.input(n_, index);
        const auto t0 = std::chrono::steady_clock::now();
        ValuePtr v = s_.input(n_, index);
        upstream_ += std::chrono::steady_clock::now() - t0;
        return v;
    }
    /// Time spent pulling inputs (upstream nodes' evaluation), when the session is timed.
    std::chrono::steady_clock::duration upstream() const { return upstream_; }
    int inputFrame(int index) const override { return s_.inputFrame(n_, index); }
    bool isConnected(int index) const override { return s_.connected(n_, index); }
    bool cancelled() const override { return s_.cancelled(); }
    void reportProgress(double f, const std::string& step) override {
        if (step != step_) {
            step_ = step;
            s_.stepStarted(n_.id, step);
        }
        s_.progress(n_.id, f);
    }
    void warn(const std::string& message) override { s_.warn(n_.id, message); }
    void reportPartialImage(std::shared_ptr<const ImageRgb> image) override { s_.partialImage(n_.id, std::move(image)); }
    SharedResources& resources() override { return s_.evaluator().resources(); }

private:
    EvalSession& s_;
    const Node& n_;
    std::string step_;
    std::chrono::steady_clock::duration upstream_{};
};

/// An evaluation leaves new results on the heap; where the process keeps a touched reserve
/// (core/util/heap_reserve.h), it is refilled in the idle time that follows.
struct RefillAfter {
    ~RefillAfter() { HeapReserve::poke(); }
};

}  // namespace

std::shared_ptr<const NodeOutputs> EvalSession::compute(const Prepared& p) {
    const Node& n = *p.node;
    const NodeType& t = *n.type;
    SessionHost host(*this, n);
    EvalContext ctx(t, n.id, frame_, p.params, host);
    const auto t0 = std::chrono::steady_clock::now();
    Evaluator::Warnings warnings;
    {
        std::lock_guard lock(root_->collectMu_);
        root_->collecting_.push_back(&warnings);
    }
    struct StopCollecting {
        EvalSession& s;
        ~StopCollecting() {
            std::lock_guard lock(s.root_->collectMu_);
            s.root_->collecting_.pop_back();
        }
    } stop{*this};
    try {
        for (size_t i = 0; i < t.inputs.size(); ++i)
            if (!t.inputs[i].optional && !connected(n, int(i)))
                throw Error("input '" + t.inputs[i].name + "' is not connected");
        t.evaluate(ctx);
        for (size_t i = 0; i < t.outputs.size(); ++i)
            if (!ctx.outputs()[i]) throw Error(t.id + " did not set its output '" + t.outputs[i].name + "'");
        if (timed())
            timing(n.id, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0 - host.upstream()).count());
        if (!warnings.empty()) {
            std::lock_guard lock(ev_.inflightMu_);
            ev_.warningsOf_[p.key] = warnings;
        }
    } catch (const NodeError&) {
        throw;  // an upstream node failed; it is named already
    } catch (const Cancelled&) {
        throw;
    } catch (const std::exception& e) {
        ev_.failures_.fetch_add(1, std::memory_order_relaxed);
        throw NodeError(n.id, e.what());
    }
    return std::make_shared<const NodeOutputs>(ctx.outputs());
}

std::shared_ptr<const NodeOutputs> EvalSession::outputsOf(const std::string& id) {
    if (cancelled()) throw Cancelled();
    const Prepared& p = prepare(id);
    const bool cacheable = p.node->type->cacheable;
    for (;;) {
        std::promise<std::shared_ptr<const NodeOutputs>> promise;
        {
            std::unique_lock lock(ev_.inflightMu_);
            if (cacheable)
                if (auto hit = ev_.cache_.find(p.key)) {
                    ev_.hits_.fetch_add(1, std::memory_order_relaxed);
                    lock.unlock();
                    replayWarnings(p.key);
                    return hit;
                }
            if (auto it = ev_.inflight_.find(p.key); it != ev_.inflight_.end()) {
                auto pending = it->second.result;
                const std::string owner = it->second.nodeId;
                lock.unlock();
                ev_.waits_.fetch_add(1, std::memory_order_relaxed);
                try {
                    auto outs = pending.get();
                    replayWarnings(p.key);
                    return outs;
                } catch (const Cancelled&) {
                    // The thread computing it was cancelled, this one was not: compute it here.
                    if (cancelled()) throw;
                    continue;
                } catch (const NodeError& e) {
                    // An identical node elsewhere failed: report it under the id asked for.
                    if (e.nodeId() == owner && owner != id) throw NodeError(id, e.what_only());
                    throw;
                }
            }
            ev_.inflight_.emplace(p.key, Evaluator::InFlight{promise.get_future().share(), id});
        }
        std::shared_ptr<const NodeOutputs> outs;
        try {
            outs = compute(p);
        } catch (...) {
            {
                std::lock_guard lock(ev_.inflightMu_);
                ev_.inflight_.erase(p.key);
            }
            promise.set_exception(std::current_exception());
            throw;
        }
        ev_.evaluations_.fetch_add(1, std::memory_order_relaxed);
        {
            // Insert before leaving the in-flight table, under its lock, so that no thread
            // finds neither and computes the result a second time.
            std::lock_guard lock(ev_.inflightMu_);
            if (cacheable) {
                size_t bytes = 0;
                for (const ValuePtr& v : *outs) bytes += v->sizeBytes();
                ev_.cache_.insert(p.key, outs, bytes);
            }
            // Forget the warnings of results the cache no longer holds, now and then.
            if (ev_.warningsOf_.size() > 4096)
                for (auto it = ev_.warningsOf_.begin(); it != ev_.warningsOf_.end();)
                    it = ev_.cache_.contains(it->first) || ev_.inflight_.count(it->first) ? std::next(it) : ev_.warningsOf_.erase(it);
            ev_.inflight_.erase(p.key);
        }
        promise.set_value(outs);
        return outs;
    }
}

Evaluator::Evaluator(size_t budgetBytes) : cache_(budgetBytes) {}

std::shared_ptr<const NodeOutputs> Evaluator::evaluateNode(const GraphData& g, std::string_view node, int frame,
                                                           const EvalOptions& opts) {
    const RefillAfter refill;
    EvalSession s(*this, g, frame, opts);
    s.nodeOrThrow(node);
    return s.outputsOf(std::string(node));
}

ValuePtr Evaluator::evaluate(const GraphData& g, std::string_view node, std::string_view output, int frame,
                             const EvalOptions& opts) {
    const RefillAfter refill;
    EvalSession s(*this, g, frame, opts);
    const Node& n = s.nodeOrThrow(node);
    const int port = n.type->outputIndex(output);
    if (port < 0) {
        std::vector<std::string> names;
        for (const PortSpec& p : n.type->outputs) names.push_back(p.name);
        throw Error(nodeWhere(node), n.type->id + " has no output '" + std::string(output) + "'" + didYouMean(output, names));
    }
    return (*s.outputsOf(std::string(node)))[size_t(port)];
}

uint64_t Evaluator::cacheKey(const GraphData& g, std::string_view node, int frame) const {
    EvalOptions opts;
    EvalSession s(const_cast<Evaluator&>(*this), g, frame, opts);
    return s.prepare(std::string(node)).key;
}

bool Evaluator::isCached(const GraphData& g, std::string_view node, int frame) const {
    return cache_.contains(cacheKey(g, node, frame));
}

void Evaluator::clearCache() {
    cache_.clear();
    {
        std::lock_guard lock(inflightMu_);
        warningsOf_.clear();
    }
    evaluations_ = hits_ = waits_ = failures_ = 0;
}

EvalStats Evaluator::stats() const {
    EvalStats s;
    s.evaluations = evaluations_.load();
    s.hits = hits_.load();
    s.waits = waits_.load();
    s.failures = failures_.load();
    s.entries = cache_.size();
    s.bytes = cache_.bytes();
    s.budget = cache_.budget();
    s.evictions = cache_.evictions();
    return s;
}

}  // namespace envy::nodes
