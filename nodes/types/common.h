#pragma once
/// \file Helpers shared by the node types: the "layer" parameter of the edits and access to
/// a scene's shared resources (transport, ray tracer, compressed transport).
#include <memory>
#include <string>
#include <vector>

#include "core/edit/layers.h"
#include "core/prt/compressed_transport.h"
#include "core/scene/raytracer.h"
#include "core/transport/background.h"
#include "core/transport/transport_source.h"
#include "nodes/node_type.h"

namespace envy::nodes {

/// The "scene" input of the nodes that read strokes drawn on the rendered image (Select,
/// TranslateHighlight, TranslateShadow), pulled at their "frame" parameter
/// (PortSpec::frameParam; addStrokeFrameParam() declares it).
PortSpec& addStrokeSceneInput(NodeDeclBuilder& b);
/// The "scene" input of such a node, at the strokes' frame. A failure of the scene there is
/// reported as this node's, saying which frame it was pulled at and why.
std::shared_ptr<const SceneValue> strokeScene(EvalContext& ctx);
/// Declares "frame": the frame the strokes were drawn on, 0 for the graph's first frame.
/// §3.3: the selection is made once, on one frame, and the edits apply at every frame, so
/// these nodes' results do not change with the frame evaluated.
void addStrokeFrameParam(NodeDeclBuilder& b);

/// Declares the "layer" enum of an edit: the foreground by default (§3.2 edits "the
/// foreground layer"), the background for the complement.
void addLayerParam(NodeDeclBuilder& b, const char* what);
/// The "layer" parameter's value.
LayerTarget layerParam(const EvalContext& ctx);

/// The exact transport of \p scene (core/transport's disk cache), opened — or precomputed,
/// reporting progress to \p ctx — on first use and shared by every node that reads the scene.
/// While it is precomputed, \p previewLight (if given) lights the partial images handed to
/// EvalContext::partialImage (core/transport/progressive_render.h).
std::shared_ptr<const TransportSource> sceneTransport(const SceneValue& scene, EvalContext& ctx,
                                                      const CubeMap* previewLight = nullptr);
/// The scene's transport if a node has opened or precomputed it already, else null (never
/// starts the precompute: for queries outside an evaluation, nodes/pixel_query.h).
std::shared_ptr<const TransportSource> sceneTransportIfOpen(const SceneValue& scene);
/// The scene's ray tracer, built once.
std::shared_ptr<const RayTracer> sceneTracer(const SceneValue& scene);
/// t̄ of the pixels of stroke group \p group ("in", "reference", …) of \p strokes
/// (core/edit/stroke_transport.h: only what they see of \p scene counts) at \p editFaceRes,
/// memoized in the evaluator's store while a value holds it (LayersValue::holding): a
/// selection re-run on a new map with the same strokes — any edit upstream of it — reads no
/// transport rows. Stroke pixels left out (they see the map) are reported as a warning of
/// the node, at every evaluation; a group that sees no geometry is an error naming it.
std::shared_ptr<const StrokeTransport> strokeTransport(const SceneValue& scene, const TransportSource& transport,
                                                       const StrokeSet& strokes, const char* group, int editFaceRes,
                                                       EvalContext& ctx);
/// The scene's background lookups for maps of \p envFaceRes (core/transport/background.h), made once.
std::shared_ptr<const SharpBackground> sceneBackground(const SceneValue& scene, int envFaceRes, EvalContext& ctx);
/// The scene's wavelet-compressed transport for \p settings (core/prt's disk cache), made once.
std::shared_ptr<const CompressedTransport> sceneCompressedTransport(const SceneValue& scene,
                                                                    const CompressionSettings& settings, EvalContext& ctx,
                                                                    const CubeMap* previewLight = nullptr);

/// Strokes of a Strokes parameter, parsed by core/edit (errors name the parameter).
StrokeSet strokesParam(const EvalContext& ctx, const char* name);
/// A Strokes parameter's load-time check: "" if core/edit parses the document, else why not.
std::string checkStrokesJson(const nlohmann::json& j);

}  // namespace envy::nodes
