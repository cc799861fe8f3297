#pragma once
/// \file Latitude-longitude environment maps, OpenEXR's convention (Imf::LatLongMap).
///
/// Pixel (x, y) of a W×H map (W = 2H) covers longitude
/// φ ∈ −2π((x + [0,1])/W − ½) and latitude θ ∈ −π((y + [0,1])/H − ½); its direction is
/// (sin φ cos θ, sin θ, cos φ cos θ): the top row is +Y (up), the centre column looks
/// down +Z, and x grows towards −X. (OpenEXR places the first and last pixel centres
/// on the poles and the seam; we use cell centres, as renderers sample.)
#include "core/image/image.h"

namespace envy {

class LatLongMap {
public:
    LatLongMap() = default;
    /// \p image must be 2:1 (width = 2·height); throws envy::Error otherwise.
    explicit LatLongMap(ImageRgb image);
    LatLongMap(int width, int height, Rgb fill = Rgb(0));

    int width() const { return image_.width; }
    int height() const { return image_.height; }
    const ImageRgb& image() const { return image_; }
    ImageRgb& image() { return image_; }
    Rgb& at(int x, int y) { return image_.at(x, y); }
    const Rgb& at(int x, int y) const { return image_.at(x, y); }

    /// Unit direction of image-plane point (px, py) in pixel units (centre = x + ½).
    Vec3 direction(float px, float py) const { return direction(px, py, width(), height()); }
    /// Image-plane point (pixel units) of a direction.
    Vec2 pixelPosition(const Vec3& dir) const { return pixelPosition(dir, width(), height()); }
    /// The same for a \p width × \p height map that need not exist (a view's layout).
    static Vec3 direction(float px, float py, int width, int height);
    static Vec2 pixelPosition(const Vec3& dir, int width, int height);
    /// Exact solid angle of any pixel in row y.
    double rowSolidAngle(int y) const;

    Rgb sampleBilinear(const Vec3& dir) const;  ///< wraps in longitude, clamps at poles
    Rgb integral() const;                        ///< ∫ L dω per channel

private:
    ImageRgb image_;
};

}  // namespace envy
