#pragma once
/// \file What the split viewer evaluates to show one node output: the scene lit by it (an
/// envy.Render: the viewed one, or the one it feeds, with "show" set to the layer asked —
/// the same node type, transport and caches, no second render path) and the map it
/// carries, with where the map view's overlays come from. Pure graph logic: the GUI asks
/// for a plan and evaluates what it names.
#include <memory>
#include <string>

#include "nodes/graph.h"
#include "nodes/value.h"

namespace envy::nodes {

struct ViewPlan {
    /// The snapshot to evaluate: the graph asked about, with the viewer's Render added or
    /// the viewed Render's "show" set to the layer asked (never the model itself).
    std::shared_ptr<const GraphData> graph;
    ImageLayer layer = ImageLayer::Sum;
    std::string renderNode;  ///< an envy.Render of graph (output "image"), "" if none
    std::string renderNote;  ///< why there is none, or what the layer does not apply to
    std::string mapNode, mapOutput;  ///< the EnvMap or Layers output drawn as a map, "" if none
    std::string mapNote;             ///< why there is none
    std::string deltaNode;  ///< the envy.Select nearest upstream of the map (its "delta"), "" if none
};

/// The id the viewer's own Render of \p node gets in ViewPlan::graph.
std::string viewerRenderId(const std::string& node);

/// Plans the view of output \p output ("" for the node's first) of \p viewed in \p g with
/// Lf, Lb or Lf + Lb (\p layer) shown:
/// - a Render: itself, "show" = layer (layers input) — its map is what feeds it;
/// - an EnvMap or Layers output: the map is that output, and the scene is lit by it
///   through an envy.Render copied from the Render it feeds (else any Render, else with
///   defaults on a Scene of the graph), with "show" = layer;
/// - a Scene: no map; the first Render it feeds.
/// \p strokeNode, when it takes strokes, must be painted on its own scene: if the plan's
/// render shows another scene (or none), the render is that of \p strokeNode's output.
/// Throws envy::Error for an unknown node or output.
ViewPlan planView(const std::shared_ptr<const GraphData>& g, const std::string& viewed, const std::string& output,
                  ImageLayer layer, const std::string& strokeNode = "");

}  // namespace envy::nodes
