#pragma once
/// \file Progress reporting and cancellation for long computations.
#include <atomic>
#include <functional>

namespace envy {

/// Called with the fraction done in [0, 1]; returns false to ask the computation to
/// stop (it then throws envy::Cancelled). May be called from worker threads, but
/// never concurrently with itself.
using ProgressFn = std::function<bool(double fraction)>;

/// Thread-safe progress counter over a known number of work items that calls a
/// ProgressFn at most every ~1% and remembers a cancellation request.
class ProgressTracker {
public:
    ProgressTracker(ProgressFn fn, size_t total);
    /// Records \p n finished items; returns false once cancellation was requested.
    bool advance(size_t n = 1);
    bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
    /// Throws envy::Cancelled if cancellation was requested.
    void throwIfCancelled() const;

private:
    ProgressFn fn_;
    size_t total_;
    std::atomic<size_t> done_{0};
    std::atomic<size_t> nextReport_{0};
    std::atomic<bool> cancelled_{false};
    std::atomic_flag reporting_ = ATOMIC_FLAG_INIT;
};

/// A ProgressFn that draws a bar on stderr when stderr is a terminal, else nothing.
ProgressFn terminalProgress(const char* label);

}  // namespace envy
