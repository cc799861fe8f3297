#pragma once
/// \file Fill-in of the background's holes (§3.1, optional as in the paper).
///
/// For each connected component C of a channel's mask (4-adjacency on the cube, across
/// face edges) and each direction ω in C:
///
///     L̂(ω) = Σ_{ω'∈∂C} L(ω')/sin(ω, ω')  /  Σ_{ω'∈∂C} 1/sin(ω, ω')
///     Lb(ω) = min(L(ω), L̂(ω)),   Lf(ω) = L(ω) − Lb(ω)
///
/// with ∂C the unselected texels edge-adjacent to C (their L is the background's) and
/// sin(ω, ω') = |ω × ω'|, the paper's rough mean-value-coordinate weight; the sum is over
/// boundary texels as written (no solid-angle weights). The sine is floored at half a
/// texel's angular size, which only matters for a boundary texel nearly antipodal to ω
/// (components larger than a hemisphere), where 1/sin would diverge. A component that
/// has no boundary (the whole sphere) is left unchanged. Lf + Lb == L stays exact.
#include "core/edit/layers.h"
#include "core/util/progress.h"

namespace envy {

/// Fills \p layers' background inside \p mask (a Selection's mask: per channel, 1 =
/// selected) and moves what the fill takes from the foreground back. \p layers must be the
/// selection's split as it made it (L = Lf + Lb the map it split): on edited layers the
/// result is not the paper's Lb = min(L, L̂), which is why the FillIn node refuses them.
Layers fillIn(const Layers& layers, const CubeMap& mask, ProgressFn progress = {});

/// L̂ for every selected texel of every channel (0 elsewhere), the interpolant fillIn()
/// uses; exposed for tests.
CubeMap fillInInterpolant(const CubeMap& map, const CubeMap& mask, ProgressFn progress = {});

}  // namespace envy
