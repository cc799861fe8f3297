#pragma once
/// \file What a progress bar shows of a running evaluation, without Qt: the node and the
/// step being worked on ("render: transport precompute"), the fraction of that step and an
/// estimate of the time left (core/util/progress.h's EtaEstimator, started afresh for
/// each step). The GUI feeds it the reports of PreviewSession and of a RenderJob and draws
/// text() and fraction(); the logic lives here so it is tested without a display.
#include <optional>
#include <string>

#include "core/util/progress.h"

namespace envy::nodes {

/// One progress report of an evaluation: \p fraction of step \p step of node \p node.
struct ProgressReport {
    std::string node;
    std::string step;  ///< "" when the node did not name it
    double fraction = 0;
};

class ProgressMonitor {
public:
    /// Forgets the previous evaluation (nothing is known of the new one yet).
    void reset();
    /// Records \p r at time \p now (seconds on any steady clock). A report of another node
    /// or step, or a fraction going back, begins a new step.
    void update(const ProgressReport& r, double now);
    /// Whether a report arrived since reset().
    bool active() const { return active_; }
    const ProgressReport& current() const { return current_; }
    double fraction() const { return current_.fraction; }
    std::optional<double> secondsLeft(double now) const;
    /// "render: transport precompute — 42%, about 35 s left" ("…, estimating time left"
    /// until the estimate is known); "" before the first report.
    std::string text(double now) const;

private:
    bool active_ = false;
    ProgressReport current_;
    EtaEstimator eta_;
};

}  // namespace envy::nodes
