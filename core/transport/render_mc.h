#pragma once
/// \file An independent Monte Carlo renderer of the same image the transport renders.
///
/// It shares no code with the transport integration (texel_integrator.h): per pixel and
/// sub-pixel sample it estimates ∫ L(ω) ρ(ω → ω_o) V(ω) max(0, ω·n_s) [ω·n_g > 0] dω by
/// multiple importance sampling (balance heuristic, Veach 1997) of
///  - the environment map: a texel picked in proportion to its power (max channel × solid
///    angle), a point uniform on its face-plane cell, pdf by solid angle;
///  - the BRDF: cosine-weighted for the diffuse lobe, Phong-lobe sampling about the mirror
///    direction for the specular one, picked in proportion to their albedos;
/// with visibility from RayTracer::occluded() and ρ from Material::eval(). Radiance is
/// read nearest-texel from the map given, so with the map renderExact() uses the two
/// renders estimate the same integral, and differ only by the transport's discretisation
/// (one visibility sample per texel, half storage) and this renderer's noise.
#include <cstdint>

#include "core/envmap/cubemap.h"
#include "core/image/image.h"
#include "core/scene/raytracer.h"
#include "core/util/progress.h"

namespace envy {

struct MonteCarloOptions {
    /// MIS sample pairs (one light, one BRDF sample) per sub-pixel position.
    int samplesPerSubpixel = 64;
    /// Sub-pixel positions per pixel, envy::subpixelPosition()'s; 0 takes the scene's
    /// samples_per_pixel, so that pixels integrate over the same points as the precompute.
    int subpixelSamples = 0;
    uint64_t seed = 1;
};

struct MonteCarloImage {
    ImageRgb image;
    ImageRgb standardError;  ///< standard error of each pixel's estimate, per channel
    uint64_t occlusionRays = 0;
};

/// Renders \p scene lit by \p light (used as it is: pass lightForTransport(env, N) to
/// compare with renderExact()). Parallel over pixels; deterministic for a given seed.
MonteCarloImage renderMonteCarlo(const Scene& scene, const RayTracer& tracer, const CubeMap& light,
                                 const MonteCarloOptions& options = {}, ProgressFn progress = {});

}  // namespace envy
