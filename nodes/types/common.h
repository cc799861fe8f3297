#pragma once
/// \file Helpers shared by the node types: the "layer" parameter of the edits and access to
/// a scene's shared resources (transport, ray tracer, compressed transport).
#include <memory>
#include <string>
#include <vector>

#include "core/edit/layers.h"
#include "core/prt/compressed_transport.h"
#include "core/scene/raytracer.h"
#include "core/transport/transport_source.h"
#include "nodes/node_type.h"

namespace envy::nodes {

/// Declares the "layer" enum of an edit: the foreground by default (§3.2 edits "the
/// foreground layer"), the background for the complement.
void addLayerParam(NodeDeclBuilder& b, const char* what);
/// The "layer" parameter's value.
LayerTarget layerParam(const EvalContext& ctx);

/// The exact transport of \p scene (core/transport's disk cache), opened — or precomputed,
/// reporting progress to \p ctx — on first use and shared by every node that reads the scene.
std::shared_ptr<const TransportSource> sceneTransport(const SceneValue& scene, EvalContext& ctx);
/// The scene's ray tracer, built once.
std::shared_ptr<const RayTracer> sceneTracer(const SceneValue& scene);
/// The scene's wavelet-compressed transport for \p settings (core/prt's disk cache), made once.
std::shared_ptr<const CompressedTransport> sceneCompressedTransport(const SceneValue& scene,
                                                                    const CompressionSettings& settings, EvalContext& ctx);

/// Strokes of a Strokes parameter, parsed by core/edit (errors name the parameter).
StrokeSet strokesParam(const EvalContext& ctx, const char* name);
/// A Strokes parameter's load-time check: "" if core/edit parses the document, else why not.
std::string checkStrokesJson(const nlohmann::json& j);

}  // namespace envy::nodes
