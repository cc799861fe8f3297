#pragma once
/// \file Selection (§3.1): split an environment map into the foreground that makes a
/// sketched lighting feature and the background, L = Lf + Lb exactly.
///
///     Δ(ω) = L(ω)·t̄_in(ω) − L(ω)·t̄_out(ω)
///     highlight / diffuse gradient:  Lf(ω) = L(ω) if  Δ(ω) > ε, else 0
///     shadow:                        Lf(ω) = L(ω) if −Δ(ω) > ε, else 0
///     Lb = L − Lf,    ε = s · 0.2 · L̄ · ρ̄   (s = epsScale, 1 by default)
///
/// Units. t̄ is the paper's t_x(ω) = ρ_x(ω)·V_x(ω)·(ω·n_x): a density per steradian (the
/// BRDF is in sr⁻¹), obtained from the integrated rows as T_j/Ω_j (stroke_transport.h).
/// Δ is then radiance per steradian, and ε is read as 0.2·L̄·ρ̄ per steradian: a direction
/// is selected when a patch dω around it changes the in-minus-out rendered difference by
/// more than 0.2·L̄·ρ̄·dω. For scale: a diffuse surface of albedo ρ̄ under a constant map
/// L̄ has L·t = L̄·ρ̄·cosθ/π ≤ 0.32·L̄·ρ̄ sr⁻¹, so with a uniform map a direction needs
/// ρ̄/π·(cosθ_in − cosθ_out) > 0.2·ρ̄, i.e. a cosine difference above 0.63. Because t̄ is
/// a density, the same ε selects the same directions at every light and edit resolution
/// (tests hold both). L̄ is CubeMap::meanIntensity() of the map being split and ρ̄ is
/// Scene::meanAlbedo(), passed in.
///
/// Per channel (the paper): each channel has its own mask. Luminance: one mask from
/// luminance(Δ) > ε applied to all three channels.
#include <array>

#include "core/edit/layers.h"
#include "core/transport/transport_source.h"
#include "core/util/progress.h"

namespace envy {

struct SelectOptions {
    FeatureKind kind = FeatureKind::Auto;
    ChannelMode channels = ChannelMode::Rgb;
    float epsScale = 1.0f;  ///< s in ε = s·0.2·L̄·ρ̄ (≥ 0)
    float meanAlbedo = 0;   ///< ρ̄ (Scene::meanAlbedo()); must be positive
    bool fillIn = false;    ///< run fillIn() on the result (§3.1, optional in the paper)
};

/// The outputs of a selection.
struct Selection {
    Layers layers;  ///< Lf, Lb (and the context)
    CubeMap mask;   ///< 1 where the channel's texel went to the foreground, else 0
    CubeMap delta;  ///< Δ per channel (the paper's Fig. 2 view: see deltaView())
    std::array<size_t, 3> selectedPerChannel{};
    size_t selectedTexels = 0;  ///< texels selected in at least one channel
};

/// Selects the feature marked by strokes.in / strokes.out on the image of \p transport.
/// \p env is the map to split, at the edit resolution (128² per face by default); \p camera
/// the scene's (averageTransport(): t̄ counts only what the strokes see of the scene; the
/// pixels left out are counted in the context's in/out). Throws envy::Error for bad
/// strokes (see rasterizeStrokes()), a stroke that sees no geometry, a non-positive ρ̄, a
/// black map, and for an empty selection, which it explains (the two strokes are lit by
/// the same region of the map, §6) rather than returning silently.
Selection selectFeature(const CubeMap& env, const TransportSource& transport, const StrokeSet& strokes,
                        const SelectOptions& options, ProgressFn progress = {}, const Camera* camera = nullptr);

/// The same from already-averaged stroke transport (what selectFeature() computes first;
/// exposed for tests and for re-selecting with other options without re-reading rows).
/// \p in and \p out must have densities at env's resolution.
Selection selectFromTransport(const CubeMap& env, StrokeTransport in, StrokeTransport out,
                              const StrokeSet& strokes, const SelectOptions& options,
                              uint64_t transportKey = 0);

/// ε = epsScale·0.2·L̄·ρ̄ for \p env (see file comment).
float selectionEpsilon(const CubeMap& env, float meanAlbedo, float epsScale);

/// The paper's Fig. 2 view of Δ: green = max(luminance(Δ), 0), red = max(−luminance(Δ), 0).
CubeMap deltaView(const CubeMap& delta);

}  // namespace envy
