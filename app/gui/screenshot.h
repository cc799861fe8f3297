#pragma once
/// \file What `envylight-gui` does with its command line (nodes/gui_args.h) once the
/// QApplication exists: open the graph, go to the frame and the viewed node, and for
/// --screenshot wait for the first complete evaluation and write the window to a PNG.
#include <QImage>
#include <QString>

#include "nodes/gui_args.h"

namespace envy::gui {

class MainWindow;

/// Applies \p args to \p w (size, graph, frame, viewed node, view options). Returns "" or
/// the error (the graph failed to load, no such node, a frame outside the range, …).
QString applyStartArgs(MainWindow& w, const nodes::GuiArgs& args);

/// Shows \p w, runs the event loop until its evaluation has settled (the transport
/// precompute included) and returns the window's picture; on an evaluation error, a null
/// image with the error in \p error.
QImage captureWhenSettled(MainWindow& w, QString* error);

/// The whole --screenshot run: 0 when the PNG is written; 2 with the error on stderr if the
/// graph fails to load or evaluate; 1 if the PNG cannot be written.
int runScreenshot(MainWindow& w, const nodes::GuiArgs& args);

}  // namespace envy::gui
