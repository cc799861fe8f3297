#pragma once
/// \file The command line of envylight-gui (docs/gui.md), parsed before any Qt object exists
/// so that --help and a bad argument need no display.
#include <optional>
#include <string>

namespace envy::nodes {

/// What `envylight-gui [GRAPH] [--screenshot PNG …]` asks for.
struct GuiArgs {
    std::string graph;       ///< the graph to open ("" for an empty one)
    bool help = false;       ///< print usage and exit 0
    std::string screenshot;  ///< write the window to this PNG after the first evaluation and exit ("" for none)
    int width = 0, height = 0;  ///< --size WxH of the window (0: the default size)
    double scale = 1.0;         ///< --scale F: the PNG is the window scaled by F, in (0, 1]
    std::optional<int> frame;   ///< --frame F
    std::string viewNode;       ///< --view NODE: the node the viewer shows
    std::string selectNode;     ///< --select NODE: the node selected (its parameters shown)
    std::string mapView;        ///< --map-view latlong|hemispheres ("" for the default)
    std::string layer;          ///< --layer fg|bg|sum ("" for the default)
};

/// Parses argv[1..]. Qt's own single-dash options (-platform xcb, -style …) are left for
/// QApplication and skipped here with their value. --size, --frame, --view, --select, --map-view
/// and --layer also apply to an interactive session. Throws envy::Error naming the argument and
/// what is wrong: an unknown option, a missing or malformed value, a second graph.
GuiArgs parseGuiArgs(int argc, const char* const* argv);

/// The usage text printed by --help.
std::string guiUsage();

}  // namespace envy::nodes
