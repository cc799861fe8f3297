#pragma once
/// \file Which light directions light one pixel: the pixel's transport row times the map,
/// B_p = Σ_j T[p][j]·L_j (§3), split into the share each texel j contributes. What a viewer
/// shows when the cursor rests on a rendered pixel.
#include <cstdint>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/transport/transport_source.h"

namespace envy {

/// One light texel's part of a pixel.
struct TexelShare {
    uint32_t texel = 0;  ///< index in the light cube map (CubeMap texel order)
    Vec3 direction{0};   ///< the texel's centre direction
    Rgb radiance{0};     ///< T[p][j]·L_j, per channel
    float share = 0;     ///< luminance(T[p][j]·L_j) / luminance(B_p)
};

struct PixelLighting {
    uint32_t pixel = 0;
    Rgb value{0};                  ///< B_p, the exact render of the pixel
    std::vector<TexelShare> top;   ///< the largest shares, largest first
    float topShare = 0;            ///< Σ of the shares in top
    size_t litTexels = 0;          ///< texels with a positive contribution
};

/// The \p count texels that light pixel \p pixel most under \p light (a map at the
/// transport's light resolution: lightForTransport()). Ties go to the lower index. Throws
/// envy::Error if \p pixel is outside the image or the resolutions differ.
PixelLighting pixelLighting(const TransportSource& transport, const CubeMap& light, uint32_t pixel, int count);

}  // namespace envy
