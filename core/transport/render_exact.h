#pragma once
/// \file The exact (uncompressed) render B = T·L of a transport matrix (§3: B_x = Σ_ω L(ω) t_x(ω)).
///
/// This is the reference every faster path (the wavelet PRT preview) is compared against,
/// and what a still frame renders when accuracy matters more than speed.
#include <cstdint>
#include <span>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/image/image.h"
#include "core/transport/transport_source.h"

namespace envy {

/// The environment map at the transport's light resolution \p faceRes: box-filtered
/// (envy::downsample, exact in energy) when \p env is finer by an integer factor,
/// otherwise resampled (envy::resample); returned as is when it already matches.
CubeMap lightForTransport(const CubeMap& env, int faceRes);

/// B_p = Σ_j T[p][j]·L_j for every pixel, per channel, with L = lightForTransport(env).
/// Streams the matrix block by block (never all of it in memory), parallel within blocks.
/// Throws envy::Cancelled if \p progress asks to stop.
ImageRgb renderExact(const TransportSource& transport, const CubeMap& env, ProgressFn progress = {});

/// B_p for the listed pixels only (through readRow(), so repeated strokes hit its cache).
/// \p light must already be at the transport's light resolution.
std::vector<Rgb> renderExactRows(const TransportSource& transport, const CubeMap& light,
                                 std::span<const uint32_t> pixels);

}  // namespace envy
