#pragma once
/// \file Blur (§3.2): convolution with normalised spherical gaussians of size 1/k,
///
///     L̃(ω) = ∫ L(ω') e^{k(ω·ω'−1)} dω' / ∫ e^{k(ω·ω'−1)} dω',
///
/// fast for any k. The discrete form is a gather over texels with weights w·Ω and the
/// kernel's integral evaluated by the same sum (so a constant map stays constant),
/// truncated where e^{k(ω·ω'−1)} < 10⁻⁴; the destinations are the map's texels.
///
/// Narrow kernels (σ = 1/√k too narrow for boxes of 2×2 texels, see levelSigmaRatio)
/// gather the texels themselves: the exact discrete sum. Wider kernels gather boxes of
/// texels: boxes of the coarsest halving level the kernel resolves where the light is
/// smooth around them, smaller boxes (or the texels) where it is not. Each box is one
/// record carrying its solid angle and its light at its energy centroid, its kernel
/// widened by its spread about it (on the sphere: exact to second order for a gaussian
/// patch), so the numerator and the normalisation share every record: a constant map
/// stays exactly constant, the boxes' sampling ripple cancels where the light is smooth,
/// and a sun or a point keeps its position and width. Kernels wider than 16 texels of a
/// coarser level are evaluated there and interpolated. Finally each channel is rescaled
/// so ∫L̃ dω = ∫L dω exactly. Accuracy and speed are in docs/selection-and-edits.md.
#include "core/envmap/cubemap.h"
#include "core/util/progress.h"

namespace envy {

/// Accuracy/speed settings of blurMap() (the defaults are what the edits use; the
/// measurements behind them are in docs/selection-and-edits.md).
struct BlurSettings {
    /// Smooth light is gathered from the boxes of the coarsest level (at most a quarter
    /// radian wide) where the kernel, widened by a box's own spread, spans at least this
    /// many box widths at the face centre; where no box level qualifies, the texels.
    /// 0.5 keeps dense maps within ~2·10⁻³ (L1) of the exact sum; larger is slower and
    /// closer (0.6: within ~1.5·10⁻³, boxes up to k ≈ 3700 at 128² instead of 6100).
    double levelSigmaRatio = 0.5;
    /// Light that is not smooth is refined down to the coarsest level where σ spans at
    /// least this many box widths (or the texels): 1 keeps detailed HDRIs within ~3·10⁻³;
    /// 2 within ~1.5·10⁻³ at two to three times the cost on them.
    double sourceSigmaRatio = 1.0;
    /// Light is smooth around a box when, over it and its four neighbours, each channel's
    /// second differences and the box's children's departures from its linear trend are
    /// at most this fraction of the channel's largest value there.
    float smoothTolerance = 0.05f;
};

/// L̃ of \p map for kernel sharpness \p k > 0 (size 1/k), energy kept exactly.
CubeMap blurMap(const CubeMap& map, double k, ProgressFn progress = {}, const BlurSettings& settings = {});

/// One discrete normalised gaussian gather: for every texel ω of a \p destFaceRes map,
/// Σ_j w_j Ω_j L_j / Σ_j w_j Ω_j over the texels j of \p src, w_j = e^{κ(ω·ω_j − 1)},
/// truncated at w < 10⁻⁴. No energy renormalisation. Exposed for tests.
CubeMap gaussianGather(const CubeMap& src, int destFaceRes, double kappa, ProgressFn progress = {});

/// A(k) = E[cos θ] of the normalised kernel e^{k(cos θ − 1)} on the sphere:
/// coth k − 1/k (k/3 for small k).
double meanCosine(double k);
/// Inverse of meanCosine() for a in (0, 1).
double sharpnessForMeanCosine(double a);

}  // namespace envy
