#pragma once
/// \file The average exact transport of a stroke's pixels (§3.1: t̄_in, t̄_out), read from
/// the shared transport store and brought to the edit resolution.
///
/// Rows of the store are integrated over light texels, T_j = ∫_texel j t(ω) dω (see
/// transport_source.h). Two forms are kept:
///  - rows: T̄_j = (1/|X|) Σ_{x∈X} T_x,j at the light resolution N. Dotting them with the
///    map box-filtered to N is *exactly* what the renderer computes for the stroke's mean
///    pixel, so contrast uses them to keep the out stroke unchanged to float precision.
///  - density: t̄(ω) = T̄_j/Ω_j, the paper's per-steradian transport (BRDF·V·cos, sr⁻¹),
///    brought to the edit resolution M (bilinear between texel centres, seamless across
///    face edges, for M ≥ N; a box sum of integrated rows for M < N). Being a density,
///    L·t̄ has the same meaning at every resolution, which the selection's ε relies on.
#include <cstdint>
#include <span>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/transport/transport_source.h"
#include "core/util/progress.h"

namespace envy {

/// Averaged transport of a set of pixels.
struct StrokeTransport {
    std::vector<uint32_t> pixels;  ///< the pixels averaged (ascending)
    int lightFaceRes = 0;          ///< N of the rows
    std::vector<Rgb> rows;         ///< T̄_j, integrated over light texels (6·N² entries)
    CubeMap density;               ///< t̄(ω) in sr⁻¹ at the edit resolution
};

/// Reads the exact rows of \p pixels from \p transport (in parallel), averages them and
/// converts them to a density at \p editFaceRes. Throws envy::Error if a pixel is out of
/// range or \p pixels is empty.
StrokeTransport averageTransport(const TransportSource& transport, std::span<const uint32_t> pixels,
                                 int editFaceRes, ProgressFn progress = {});

/// t = T_j/Ω_j at light resolution \p lightFaceRes, brought to \p editFaceRes (see file
/// comment). For M < N, N must be a multiple of M.
CubeMap transportDensity(std::span<const Rgb> rows, int lightFaceRes, int editFaceRes);

/// \p map at light resolution \p lightFaceRes the way the renderer sees it: box-filtered
/// when the resolutions divide (energy-exact), otherwise resampled.
CubeMap mapAtLightResolution(const CubeMap& map, int lightFaceRes);

/// Σ_j T̄_j·L_j with L = \p mapAtN already at the rows' resolution: the rendered mean
/// colour of the stroke's pixels (per channel).
Rgb renderWithRows(std::span<const Rgb> rows, const CubeMap& mapAtN);

/// The direction where luminance(\p density) is largest — the "direction of maximum
/// average transport" of §3.2's highlight translation — refined below the texel size by
/// the centroid of the peak's neighbourhood.
Vec3 maxTransportDirection(const CubeMap& density);

}  // namespace envy
