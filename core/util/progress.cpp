#include "core/util/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/util/error.h"

namespace envy {

ProgressTracker::ProgressTracker(ProgressFn fn, size_t total)
    : fn_(std::move(fn)), total_(total == 0 ? 1 : total) {}

bool ProgressTracker::advance(size_t n) {
    size_t done = done_.fetch_add(n, std::memory_order_relaxed) + n;
    if (!fn_ || cancelled()) return !cancelled();
    size_t next = nextReport_.load(std::memory_order_relaxed);
    if (done < next && done < total_) return true;
    // Only one thread reports at a time; the others carry on.
    if (reporting_.test_and_set(std::memory_order_acquire)) return !cancelled();
    nextReport_.store(done + total_ / 100 + 1, std::memory_order_relaxed);
    if (!fn_(std::min(1.0, double(done) / double(total_)))) cancelled_.store(true);
    reporting_.clear(std::memory_order_release);
    return !cancelled();
}

void ProgressTracker::throwIfCancelled() const {
    if (cancelled()) throw Cancelled();
}

void EtaEstimator::reset() { *this = EtaEstimator(); }

void EtaEstimator::update(double fraction, double seconds) {
    fraction = std::clamp(fraction, 0.0, 1.0);
    if (!started_ || fraction < last_) {
        started_ = true;
        t0_ = seconds;
        f0_ = fraction;
    }
    tLast_ = seconds;
    last_ = fraction;
}

std::optional<double> EtaEstimator::secondsLeft(double now) const {
    if (!started_) return std::nullopt;
    if (last_ >= 1.0) return 0.0;
    const double done = last_ - f0_, spent = tLast_ - t0_;
    if (last_ < kMinFraction || done <= 0 || spent < kMinSeconds) return std::nullopt;
    const double atLast = (1.0 - last_) * spent / done;
    return std::max(0.0, atLast - std::max(0.0, now - tLast_));
}

std::string formatTimeLeft(double seconds) {
    const long s = std::lround(std::max(0.0, seconds));
    if (s < 1) return "almost done";
    char buf[64];
    if (s < 60) std::snprintf(buf, sizeof buf, "about %ld s left", s);
    else if (s < 3600) std::snprintf(buf, sizeof buf, "about %ld min %ld s left", s / 60, s % 60);
    else std::snprintf(buf, sizeof buf, "about %ld h %ld min left", s / 3600, (s % 3600) / 60);
    return buf;
}

ProgressFn terminalProgress(const char* label) {
    if (!isatty(STDERR_FILENO)) return {};
    std::string name = label;
    return [name](double f) {
        const int width = 40;
        int filled = int(f * width + 0.5);
        std::string bar(size_t(filled), '#');
        bar.resize(width, '.');
        std::fprintf(stderr, "\r%s [%s] %3d%%", name.c_str(), bar.c_str(), int(f * 100 + 0.5));
        if (f >= 1.0) std::fprintf(stderr, "\n");
        std::fflush(stderr);
        return true;
    };
}

}  // namespace envy
