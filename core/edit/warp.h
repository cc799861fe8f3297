#pragma once
/// \file Geometric edits of a layer that move its light around the sphere (§3.2):
/// rotation (translation of a feature) and sharpening (shrinking toward a centre).
///
/// Both read the source bilinearly (seamless across face edges) at the pre-image of each
/// destination texel. Where the mapping shrinks the source (a destination texel covers
/// several source texels) the destination texel is supersampled m×m, m = ⌈√(area ratio)⌉
/// capped at 4, so no source texel falls between samples and a one-texel sun is never
/// lost; where it does not, one sample at the texel centre is used, which makes the
/// identity (a rotation by 360°, a sharpen by s = 1) exact. Energy is then restored by a
/// per-channel rescale: globally for a rotation (which preserves ∫L dω), per connected
/// component for sharpening (§3.2: "total foreground energy is not changed").
#include <optional>

#include "core/envmap/cubemap.h"

namespace envy {

/// L'(ω) = L(R⁻¹ω): the light at direction d moves to R·d. ∫L' dω = ∫L dω exactly.
CubeMap rotateMap(const CubeMap& map, const Mat3& r);

/// Sharpen (§3.2): every 4-connected component C of the map's support (texels with any
/// non-zero channel) shrinks toward its centre ω_c by the ratio \p s:
///
///     L̃_C(ω) = L_C(R(ω_c × ω, θ/s)·ω_c),   θ = ∠(ω, ω_c),
///
/// i.e. the direction at angle θ from ω_c reads the source at angle θ/s along the same
/// great circle, so a feature of angular radius r becomes one of radius s·r for
/// s ∈ (0, 1] (s = 1 is the identity; s > 1 enlarges). The paper writes the rotation
/// angle as sθ, which with this lookup would enlarge for s < 1; we read s as the ratio of
/// the result's size to the original's so that "shrink by s" holds. ω_c is the
/// component's brightest texel (luminance) unless \p centre is given (then it is used for
/// every component). Each component keeps its energy per channel.
CubeMap sharpenMap(const CubeMap& map, double s, std::optional<Vec3> centre = std::nullopt);

}  // namespace envy
