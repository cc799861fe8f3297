#pragma once
/// \file Stroke-driven translation of lighting features (§3.2): a reference stroke marks
/// where the feature is, a target stroke where it should go; the target layer (the
/// foreground by default) is rotated by the minimal rotation taking ω_r to ω_t.
#include "core/edit/layers.h"
#include "core/edit/stroke_transport.h"
#include "core/scene/raytracer.h"
#include "core/transport/transport_source.h"
#include "core/util/progress.h"

namespace envy {

/// What a translation did.
struct TranslationResult {
    Layers layers;
    Mat3 rotation{1};          ///< minimal rotation taking `from` to `to`
    Vec3 from{0}, to{0};       ///< ω_r, ω_t
    Vec3 pivot{0};             ///< shadows: the mean occluder intersection
    size_t occluderHits = 0;   ///< shadows: reference rays that met an occluder
    float targetOccluded = 0;  ///< shadows: fraction of target points the moved light's ray finds blocked
    size_t referencePixels = 0, targetPixels = 0;  ///< shadows: pixels the strokes cover
    size_t referenceMissed = 0;  ///< shadows: reference pixels left out, seeing the map, not the scene
    size_t targetMissed = 0;     ///< shadows: target pixels left out likewise
};

/// Highlights: ω_r, ω_t are the directions of maximum average transport (luminance of
/// t̄, the exact rows at the edit resolution, of what the strokes see of the scene:
/// averageTransport() with \p camera) of strokes.reference and strokes.target.
TranslationResult translateHighlight(const Layers& layers, const TransportSource& transport,
                                     const StrokeSet& strokes, LayerTarget target = LayerTarget::Foreground,
                                     ProgressFn progress = {}, const Camera* camera = nullptr);
/// The same from the strokes' averaged transports (averageTransport at the layer's face
/// resolution), for callers that keep them: moving only the target stroke then reads only
/// its rows.
TranslationResult translateHighlight(const Layers& layers, const StrokeTransport& reference,
                                     const StrokeTransport& target, LayerTarget layer = LayerTarget::Foreground);

/// Shadows: rays from the target layer's brightest direction toward the scene points of
/// the reference stroke's pixels find the occluders; the pivot is the mean of all their
/// intersections before the points (entries and exits: inside the occluder); ω_r and
/// ω_t are the mean directions from the reference and target points through the pivot.
/// Throws envy::Error when the reference is not in that light's shadow (no occluder hit)
/// or the target is impossible: no target pixel sees the scene, the target surface
/// would face away from the moved light, or no target point would be shadowed by it.
TranslationResult translateShadow(const Layers& layers, const TransportSource& transport,
                                  const RayTracer& tracer, const StrokeSet& strokes,
                                  LayerTarget target = LayerTarget::Foreground);

}  // namespace envy
