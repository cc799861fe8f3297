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
///
/// Only what the stroke sees of the scene is averaged. A sub-sample that misses the scene
/// puts weight 1/spp on the light texel of its view direction (precompute.h), a density of
/// ~1/Ω_j sr⁻¹ — hundreds of times a lit surface's. One such pixel in the mean swamps the
/// stroke (near a silhouette the selection would grab sky texels, `auto` pick the wrong
/// kind, a highlight translation take the view direction for ω_r). So t̄ is the mean over
/// the sub-samples that hit geometry, t̄ = Σ_x S_x / Σ_x c_x, with c_x the pixel's coverage
/// and S_x its row less its missed part (1 − c_x)·e_j:
///  - a pixel of coverage 0 (it sees only the map) is dropped;
///  - an edge pixel (0 < c < 1) is kept when its four corner rays fall in one light texel:
///    the rays through a pixel form the convex cone of its corner rays and a texel's cone
///    is convex, so every missed sub-sample saw that texel and (1 − c) is subtracted there
///    exactly (to the store's f16 rounding; negative remainders are clamped to 0);
///  - an edge pixel straddling a light texel edge is dropped too: which of its texels the
///    missed sub-samples saw is not stored.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/scene/scene.h"
#include "core/transport/transport_source.h"
#include "core/util/progress.h"

namespace envy {

/// Averaged transport of the scene a set of pixels sees.
struct StrokeTransport {
    std::vector<uint32_t> pixels;  ///< the pixels averaged: the stroke's that see the scene (ascending)
    size_t strokePixels = 0;       ///< pixels the stroke covers, averaged or dropped
    size_t missedPixels = 0;       ///< dropped: every sub-sample sees the map, not the scene
    size_t unresolvedEdgePixels = 0;  ///< dropped: edge pixels whose missed part cannot be located
    double coverage = 0;           ///< Σ c_x over the pixels averaged (the mean's denominator)
    int lightFaceRes = 0;          ///< N of the rows
    std::vector<Rgb> rows;         ///< T̄_j, integrated over light texels (6·N² entries)
    CubeMap density;               ///< t̄(ω) in sr⁻¹ at the edit resolution
};

/// Reads the exact rows of \p pixels from \p transport (in parallel), averages what they
/// see of the scene (file comment) and converts it to a density at \p editFaceRes.
/// \p camera is the scene's, whose rays made the rows: it tells which light texel an edge
/// pixel's missed sub-samples saw; without one (synthetic transports), edge pixels are
/// dropped. Throws envy::Error at \p where (the stroke group, "parameter 'strokes': /in")
/// if a pixel is out of range, \p pixels is empty, the camera's image is not the
/// transport's, or no pixel sees the scene.
StrokeTransport averageTransport(const TransportSource& transport, std::span<const uint32_t> pixels,
                                 int editFaceRes, ProgressFn progress = {}, const Camera* camera = nullptr,
                                 const std::string& where = "strokes");

/// "3 of 40 pixels of the in strokes see the map, not the scene, and were left out of
/// their average transport (…)", or "" when none was dropped: what nodes and the CLI report.
std::string droppedPixelsNote(const StrokeTransport& t, const std::string& group);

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
