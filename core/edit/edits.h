#pragma once
/// \file Editing operations on a selection's layers (§3.2). Each acts on the foreground by
/// default and can target the background instead; the other layer is left as it is
/// (contrast scales both, by definition). They return new Layers (the context is shared).
#include <optional>
#include <string>

#include "core/edit/blur.h"
#include "core/edit/layers.h"
#include "core/util/progress.h"

namespace envy {

/// Brightness and tint: L' = α·L for the target layer, α an RGB colour (α = 0 removes
/// the feature).
Layers adjustBrightness(const Layers& layers, const Rgb& alpha, LayerTarget target = LayerTarget::Foreground);

/// The scales of a contrast edit.
struct ContrastFactors {
    Rgb alpha{1};
    Rgb beta{1};           ///< the other layer's scale, as applied
    Rgb alphaBound{0};     ///< per channel, the largest α with β ≥ 0 (∞ when unbounded)
    bool clamped = false;  ///< β would have been negative somewhere and was set to 0
    std::string note;      ///< why the out stroke could not be kept, when it could not
};

/// The outcome of a contrast edit: the factors and the scaled layers.
struct ContrastResult : ContrastFactors {
    Layers layers;
};

/// Contrast (§3.2): L'_t = α·L_t, L'_o = β·L_o with
///     β = 1 + (1 − α)·∫L_t t̄_out / ∫L_o t̄_out,
/// t the target layer and o the other, so the out stroke's rendered mean is unchanged.
/// The integrals are evaluated as the renderer does (the layers box-filtered to the
/// light resolution, dotted with the out stroke's exact averaged rows), so the out
/// stroke is kept to float precision. When β would be negative (α beyond alphaBound:
/// "there is a bound to how much contrast can be increased") it is clamped to 0 and the
/// result says so. Needs layers.context (throws envy::Error otherwise).
ContrastResult adjustContrast(const Layers& layers, const Rgb& alpha,
                              LayerTarget target = LayerTarget::Foreground);
/// The factors of adjustContrast() alone, for a caller that applies them itself (the
/// node graph scales layers by weight, without touching texels): \p target is the layer
/// scaled by α, \p other the one scaled by β, \p context the selection's.
ContrastFactors contrastFactors(const CubeMap& target, const CubeMap& other, const SelectionContext& context,
                                const Rgb& alpha);

/// Rotation of the target layer by \p r (the light at d moves to r·d), energy kept.
Layers rotateLayer(const Layers& layers, const Mat3& r, LayerTarget target = LayerTarget::Foreground);

/// Blur of the target layer with the normalised spherical gaussian of size 1/k (blur.h).
Layers blurLayer(const Layers& layers, double k, LayerTarget target = LayerTarget::Foreground,
                 ProgressFn progress = {}, const BlurSettings& settings = {});

/// Sharpen of the target layer by ratio s toward its components' brightest directions
/// (or \p centre), energy kept per component.
Layers sharpenLayer(const Layers& layers, double s, std::optional<Vec3> centre = std::nullopt,
                    LayerTarget target = LayerTarget::Foreground);

}  // namespace envy
