#include "nodes/progress_monitor.h"

#include <cmath>

namespace envy::nodes {

void ProgressMonitor::reset() { *this = ProgressMonitor(); }

void ProgressMonitor::update(const ProgressReport& r, double now) {
    if (!active_ || r.node != current_.node || r.step != current_.step) eta_.reset();
    active_ = true;
    current_ = r;
    eta_.update(r.fraction, now);  // resets itself when the fraction goes back
}

std::optional<double> ProgressMonitor::secondsLeft(double now) const {
    return active_ ? eta_.secondsLeft(now) : std::nullopt;
}

std::string ProgressMonitor::text(double now) const {
    if (!active_) return "";
    std::string s = current_.node;
    if (!current_.step.empty()) s += ": " + current_.step;
    s += " — " + std::to_string(int(std::floor(current_.fraction * 100))) + "%, ";
    const auto left = secondsLeft(now);
    s += left ? formatTimeLeft(*left) : std::string("estimating time left");
    return s;
}

}  // namespace envy::nodes
