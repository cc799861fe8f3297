#pragma once
/// \file The default layout of envylight-gui's window (docs/gui.md, "Layout"), in pixels, from
/// the size the panes share. Qt-free so that the policy is tested on its own; the window
/// applies it (app/gui/window_layout.cpp).
namespace envy::nodes {

/// Each pane's smallest size: no splitter drag makes a pane smaller (none can vanish).
struct PaneMinimums {
    static constexpr int kViewerWidth = 240, kViewerHeight = 130;
    static constexpr int kGraphHeight = 130;
    static constexpr int kParamsWidth = 280;
};

/// How the panes share \p width × \p height (the window's central area): the parameter
/// panel on the right, the viewer over the node graph on the left.
struct PaneSizes {
    int viewerHeight = 0, graphHeight = 0;  ///< the left column, top to bottom
    int leftWidth = 0, paramsWidth = 0;     ///< left column, parameter panel
};

/// The default: the parameter panel a quarter of the width (at least 320 px, wide enough for
/// a colour's three boxes, at most 480 px); the node graph 38% of the height (at least
/// 220 px: a row of nodes with room to wire them); the viewer the rest. Never below
/// PaneMinimums while the area allows; on an area too small for the minimums the two sides
/// share it in proportion.
PaneSizes defaultPaneSizes(int width, int height);

}  // namespace envy::nodes
