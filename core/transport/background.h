#pragma once
/// \file Showing the environment behind the scene at the map's own resolution.
///
/// The transport sees the map at the light resolution (6·N² texels, N = 32 by default), so
/// pixels that miss the scene render the map as coarse blocks — right for B = T·L, but a
/// compositor expects to see the plate behind the object. This pass redraws what missed
/// from the full-resolution map; it changes only background, never lit surfaces. It is
/// linear in the map, so it may be applied to each layer's render before they are summed.
#include <array>
#include <cstdint>
#include <vector>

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

/// drawSharpBackground() with its lookups worked out once for a transport, a camera and a
/// map resolution: which pixels missed, their view directions' bilinear taps and light
/// texels. A preview that redraws the background for several maps of one resolution (one
/// per layer, every frame) then only sums taps.
class SharpBackground {
public:
    SharpBackground(const TransportSource& transport, const Camera& camera, int envFaceRes);

    int envFaceRes() const { return envRes_; }
    /// What drawSharpBackground(image, transport, camera, env) does, to float rounding.
    /// Throws envy::Error if \p image or \p env is not of the sizes given at construction.
    void draw(ImageRgb& image, const CubeMap& env) const;
    size_t sizeBytes() const;

private:
    struct Tap {
        uint32_t texel;
        float weight;
    };
    /// A pixel to redraw: taps_[first, last) of the map, and for an edge pixel (partly
    /// covered) the light texel its missed fraction saw, with that fraction.
    struct Redraw {
        uint32_t pixel;
        uint32_t first, last;
        int32_t lightTexel;  ///< −1: the pixel missed entirely and is replaced
        float missed;        ///< 1 − coverage
    };
    int width_, height_, envRes_, lightRes_;
    std::vector<Redraw> redraws_;
    std::vector<Tap> taps_;
};

}  // namespace envy
