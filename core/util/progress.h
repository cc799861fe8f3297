#pragma once
/// \file Progress reporting and cancellation for long computations.
#include <atomic>
#include <functional>
#include <optional>
#include <string>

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

/// Estimates the time left of one step from the fractions it reported and when: the mean
/// rate since the step's first report, extrapolated to 1, counting down between reports.
/// The mean rate suits the long steps here (the transport precompute, the wavelet
/// compression), whose work items all cost about the same. Times are seconds on any clock
/// (tests pass their own). Not thread-safe: one owner feeds it.
class EtaEstimator {
public:
    /// Forgets everything (a new step begins).
    void reset();
    /// Records that \p fraction of the step was done at time \p seconds. A fraction lower
    /// than the last one starts the step over.
    void update(double fraction, double seconds);
    /// Seconds left at time \p now, or nothing until enough is known: at least
    /// kMinFraction done and kMinSeconds passed since the first report.
    std::optional<double> secondsLeft(double now) const;
    double fraction() const { return last_; }

    static constexpr double kMinFraction = 0.01;
    static constexpr double kMinSeconds = 0.5;

private:
    bool started_ = false;
    double t0_ = 0, f0_ = 0;        // the first report
    double tLast_ = 0, last_ = 0;   // the latest
};

/// "about 40 s left", "about 3 min 10 s left", "about 2 h 5 min left", "almost done".
std::string formatTimeLeft(double seconds);

/// A ProgressFn that draws a bar on stderr when stderr is a terminal, else nothing.
ProgressFn terminalProgress(const char* label);

}  // namespace envy
