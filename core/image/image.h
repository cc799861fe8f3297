#pragma once
/// \file A plain RGB float image: what every reader returns and every writer takes.
#include <cstddef>
#include <vector>

#include "core/util/math.h"

namespace envy {

/// Row-major RGB float image, (0,0) at the top-left, linear radiance.
struct ImageRgb {
    int width = 0;
    int height = 0;
    std::vector<Rgb> pixels;

    ImageRgb() = default;
    ImageRgb(int w, int h, Rgb fill = Rgb(0)) : width(w), height(h), pixels(size_t(w) * size_t(h), fill) {}

    Rgb& at(int x, int y) { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
    const Rgb& at(int x, int y) const { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
    bool empty() const { return pixels.empty(); }
};

/// How an image is to be read as an environment map (OpenEXR's `envmap` attribute).
enum class EnvmapLayout {
    None,     ///< a plain image (no `envmap` attribute)
    LatLong,  ///< Imf::ENVMAP_LATLONG: width = 2·height
    Cube,     ///< Imf::ENVMAP_CUBE: six square faces stacked vertically, height = 6·width
};

}  // namespace envy
