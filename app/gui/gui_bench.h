#pragma once
/// \file `envylight-gui --bench GRAPH`: the latency of the real window, from a posted
/// parameter-change event (a spin box's new value, a stroke painted on the viewer) to the
/// viewer's repaint with the new image — the `gui` section of `envylight bench`, which runs
/// this as a subprocess so that the CLI links no Qt (docs/benchmarks.md, docs/cli.md).
#include <QStringList>

namespace envy::gui {

/// Whether argv asks for the bench (its first argument is --bench).
bool wantsBench(int argc, char** argv);
/// Runs it: `--bench GRAPH [--runs N] [--cache DIR]`; prints one JSON object on stdout and
/// returns 0, or an error on stderr and 2. Needs a QApplication.
int runGuiBench(const QStringList& args);

}  // namespace envy::gui
