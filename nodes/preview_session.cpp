#include "nodes/preview_session.h"

#include <algorithm>
#include <chrono>
#include <map>

namespace envy::nodes {

PreviewSession::PreviewSession(Evaluator& evaluator, Callback onResult, Progress onProgress, Partial onPartial)
    : evaluator_(evaluator), onResult_(std::move(onResult)), onProgress_(std::move(onProgress)),
      onPartial_(std::move(onPartial)) {
    worker_ = std::thread([this] { run(); });
}

PreviewSession::~PreviewSession() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
        pending_.reset();
        if (runningToken_) runningToken_->cancel();
    }
    changed_.notify_all();
    worker_.join();
}

void PreviewSession::request(PreviewRequest r) {
    if (!r.graph) throw Error("preview", "a request needs a graph snapshot");
    // The key is computed from the graph alone (nothing runs); a request whose result has
    // the running one's key is answered by it from the cache once it finishes.
    uint64_t key = 0;
    try {
        key = evaluator_.cacheKey(*r.graph, r.node, r.frame);
    } catch (const std::exception&) {
        // An unknown node: the evaluation reports it as the result's error.
    }
    {
        std::lock_guard lock(mutex_);
        if (running_ && runningToken_ &&
            (key != runningKey_ || r.output != running_->output || r.frame != running_->frame))
            runningToken_->cancel();
        pending_ = std::move(r);
        pendingKey_ = key;
    }
    changed_.notify_all();
}

void PreviewSession::cancel() {
    {
        std::lock_guard lock(mutex_);
        pending_.reset();
        if (runningToken_) runningToken_->cancel();
    }
    changed_.notify_all();
}

bool PreviewSession::busy() const {
    std::lock_guard lock(mutex_);
    return pending_ || running_;
}

void PreviewSession::waitIdle() const {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return !pending_ && !running_; });
}

uint64_t PreviewSession::evaluationsStarted() const {
    std::lock_guard lock(mutex_);
    return started_;
}

uint64_t PreviewSession::evaluationsCancelled() const {
    std::lock_guard lock(mutex_);
    return cancelled_;
}

void PreviewSession::run() {
    std::unique_lock lock(mutex_);
    for (;;) {
        changed_.wait(lock, [&] { return stopping_ || pending_.has_value(); });
        if (stopping_) return;
        running_ = std::move(pending_);
        runningKey_ = pendingKey_;
        pending_.reset();
        auto token = std::make_shared<CancelToken>();
        runningToken_ = token;
        ++started_;
        const PreviewRequest r = *running_;
        lock.unlock();
        std::optional<PreviewResult> result;
        try {
            result = evaluate(r, *token);
        } catch (const Cancelled&) {
        }
        if (result) deliver(*result);
        lock.lock();
        if (!result) ++cancelled_;
        running_.reset();
        runningToken_.reset();
        changed_.notify_all();
    }
}

PreviewResult PreviewSession::evaluate(const PreviewRequest& r, CancelToken& token) {
    PreviewResult out;
    out.revision = r.revision;
    out.node = r.node;
    out.output = r.output;
    out.frame = r.frame;
    EvalOptions opts;
    opts.cancel = &token;
    // The step each node's reports are of (EvalOptions::step comes first).
    std::mutex stepMu;
    std::map<std::string, std::string> steps;
    if (onProgress_) {
        opts.step = [&](const std::string& node, const std::string& step) {
            std::lock_guard lock(stepMu);
            steps[node] = step;
        };
        opts.progress = [&](const std::string& node, double f) {
            ProgressReport report{node, {}, f};
            {
                std::lock_guard lock(stepMu);
                if (auto it = steps.find(node); it != steps.end()) report.step = it->second;
            }
            onProgress_(r.revision, report);
        };
    }
    if (onPartial_)
        opts.partialImage = [&](const std::string& node, std::shared_ptr<const ImageRgb> image) {
            onPartial_(r.revision, node, std::move(image));
        };
    opts.warning = [&out](const std::string& node, const std::string& message) {
        const std::pair<std::string, std::string> w(node, message);
        if (std::find(out.warnings.begin(), out.warnings.end(), w) == out.warnings.end()) out.warnings.push_back(w);
    };
    const auto t0 = std::chrono::steady_clock::now();
    try {
        out.value = evaluator_.evaluate(*r.graph, r.node, r.output, r.frame, opts);
    } catch (const Cancelled&) {
        throw;
    } catch (const NodeError& e) {
        out.error = e.what();
        out.errorNode = e.nodeId();
    } catch (const std::exception& e) {
        out.error = e.what();
    }
    out.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

void PreviewSession::deliver(const PreviewResult& result) {
    std::lock_guard lock(deliverMutex_);
    if (onResult_) onResult_(result);
}

}  // namespace envy::nodes
