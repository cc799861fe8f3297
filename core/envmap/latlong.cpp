#include "core/envmap/latlong.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/util/error.h"

namespace envy {

LatLongMap::LatLongMap(ImageRgb image) : image_(std::move(image)) {
    if (image_.width != 2 * image_.height || image_.height <= 0)
        throw Error("a lat-long map must be 2:1 (width = 2·height), got " + std::to_string(image_.width) + "×" +
                    std::to_string(image_.height));
}

LatLongMap::LatLongMap(int width, int height, Rgb fill) : LatLongMap(ImageRgb(width, height, fill)) {}

Vec3 LatLongMap::direction(float px, float py, int width, int height) {
    // Imf::LatLongMap::direction with cell-centred pixels.
    const float lat = -kPi * (py / float(height) - 0.5f);
    const float lon = -2.0f * kPi * (px / float(width) - 0.5f);
    return Vec3(std::sin(lon) * std::cos(lat), std::sin(lat), std::cos(lon) * std::cos(lat));
}

Vec2 LatLongMap::pixelPosition(const Vec3& d, int width, int height) {
    const float r = std::sqrt(d.x * d.x + d.z * d.z);
    const float lat = std::atan2(d.y, r);
    const float lon = (d.x == 0 && d.z == 0) ? 0.0f : std::atan2(d.x, d.z);
    return Vec2((lon / (-2.0f * kPi) + 0.5f) * float(width), (lat / -kPi + 0.5f) * float(height));
}

double LatLongMap::rowSolidAngle(int y) const {
    const double latTop = kPiD * (0.5 - double(y) / height());
    const double latBottom = kPiD * (0.5 - double(y + 1) / height());
    return (2.0 * kPiD / width()) * (std::sin(latTop) - std::sin(latBottom));
}

Rgb LatLongMap::sampleBilinear(const Vec3& dir) const {
    const Vec2 p = pixelPosition(dir);
    const float fx = p.x - 0.5f, fy = p.y - 0.5f;
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const float tx = fx - float(x0), ty = fy - float(y0);
    auto fetch = [&](int x, int y) -> const Rgb& {
        x = ((x % width()) + width()) % width();
        y = std::clamp(y, 0, height() - 1);
        return image_.at(x, y);
    };
    const Rgb top = fetch(x0, y0) * (1 - tx) + fetch(x0 + 1, y0) * tx;
    const Rgb bottom = fetch(x0, y0 + 1) * (1 - tx) + fetch(x0 + 1, y0 + 1) * tx;
    return top * (1 - ty) + bottom * ty;
}

Rgb LatLongMap::integral() const {
    glm::dvec3 sum(0);
    for (int y = 0; y < height(); ++y) {
        glm::dvec3 row(0);
        for (int x = 0; x < width(); ++x) row += glm::dvec3(image_.at(x, y));
        sum += row * rowSolidAngle(y);
    }
    return Rgb(sum);
}

}  // namespace envy
