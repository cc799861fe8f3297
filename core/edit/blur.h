#pragma once
/// \file Blur (§3.2): convolution with normalised spherical gaussians of size 1/k,
///
///     L̃(ω) = ∫ L(ω') e^{k(ω·ω'−1)} dω' / ∫ e^{k(ω·ω'−1)} dω',
///
/// fast for any k. The discrete form is a gather over texels with weights w·Ω and the
/// kernel's integral evaluated by the same sum (so a constant map stays constant),
/// truncated where e^{k(ω·ω'−1)} < 10⁻⁴ (whole tiles beyond the cut-off are skipped;
/// texels inside a kept tile all count, so the truncation only ever adds accuracy).
///
/// Narrow kernels (σ = 1/√k under 2·levelSigmaRatio texels of the map) are evaluated
/// that way at the map's resolution. Wider kernels, whose result is smooth, are evaluated
/// at destinations on the coarsest level R = N/2^m (R ≥ minLevel) where σ spans
/// levelSigmaRatio texels, from sources box-filtered to the coarsest level where σ spans
/// sourceSigmaRatio texels — each coarse source placed at its energy centroid, its kernel
/// widened by its own spread, so a sun keeps its position and width — with a gaussian
/// k_c; then a second, narrow gaussian gather (σ_i ≈ σ/√2, 0.5–0.6 coarse texels) brings
/// the result back to full resolution, smoothly, unlike bilinear upsampling. Zonal
/// convolutions multiply Legendre moments, so k_c is chosen for the requested kernel's
/// first moment, E[cos θ] = A(k) = coth k − 1/k = A_c·A_i, each factor the moment the
/// discrete step really applies on its grid: a point light spreads to the expected
/// angular width at every level. Finally each channel is rescaled so ∫L̃ dω = ∫L dω exactly.
#include "core/envmap/cubemap.h"
#include "core/util/progress.h"

namespace envy {

/// Accuracy/speed settings of blurMap() (the defaults are what the edits use; the
/// measurements behind them are in docs/selection-and-edits.md).
struct BlurSettings {
    /// Destinations of a wide kernel are computed at the coarsest level where σ spans at
    /// least this many of its texels (texel size 2/R at the face centre), then
    /// interpolated. Below 0.7 the sampling ripple grows past 1%.
    double levelSigmaRatio = 0.7;
    /// Sources of a wide kernel are box-filtered to the coarsest level where σ spans at
    /// least this many texels. 1.5 keeps sharp extended light within 0.6% (L1) of the
    /// exact sum; 1.0 is up to twice as fast on dense layers and within 3%.
    double sourceSigmaRatio = 1.5;
    /// Coarsest level (texels per face edge) for wide kernels: below 16 the moment
    /// matching of the steps stops being accurate.
    int minLevel = 16;
};

/// L̃ of \p map for kernel sharpness \p k > 0 (size 1/k), energy kept exactly.
CubeMap blurMap(const CubeMap& map, double k, ProgressFn progress = {}, const BlurSettings& settings = {});

/// One discrete normalised gaussian gather: for every texel ω of a \p destFaceRes map,
/// Σ_j w_j Ω_j L_j / Σ_j w_j Ω_j over the texels j of \p src, w_j = e^{κ(ω·ω_j − 1)},
/// truncated at w < 10⁻⁴ by tiles. No energy renormalisation. Exposed for tests.
CubeMap gaussianGather(const CubeMap& src, int destFaceRes, double kappa, ProgressFn progress = {});

/// A(k) = E[cos θ] of the normalised kernel e^{k(cos θ − 1)} on the sphere:
/// coth k − 1/k (k/3 for small k).
double meanCosine(double k);
/// Inverse of meanCosine() for a in (0, 1).
double sharpnessForMeanCosine(double a);

}  // namespace envy
