#pragma once
/// \file Showing the environment behind the scene at the map's own resolution.
///
/// The transport sees the map at the light resolution (6·N² texels, N = 32 by default), so
/// pixels that miss the scene render the map as coarse blocks — right for B = T·L, but a
/// compositor expects to see the plate behind the object. This pass redraws what missed
/// from the full-resolution map; it changes only background, never lit surfaces.
#include "core/envmap/cubemap.h"
#include "core/image/image.h"
#include "core/scene/scene.h"
#include "core/transport/transport_source.h"

namespace envy {

/// For every pixel of \p image (rendered from \p transport with \p env) replaces the
/// contribution of sub-samples that missed the scene, L_light(view), by the bilinear
/// lookup of \p env: exactly, per sub-sample, where the whole pixel missed (coverage 0);
/// at edge pixels through the centre view direction, weighted by 1 − coverage.
void drawSharpBackground(ImageRgb& image, const TransportSource& transport, const Camera& camera, const CubeMap& env);

}  // namespace envy
