#include "nodes/color_swatch.h"

#include <algorithm>
#include <cmath>

namespace envy::nodes {

double srgbEncode(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}

double srgbDecode(double v) {
    v = std::clamp(v, 0.0, 1.0);
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

double swatchScale(const glm::dvec3& c) { return std::max({c.x, c.y, c.z, 1.0}); }

std::array<int, 3> swatchOf(const glm::dvec3& c) {
    const double s = swatchScale(c);
    std::array<int, 3> out{};
    for (int i = 0; i < 3; ++i) out[size_t(i)] = int(std::lround(255 * srgbEncode(c[i] / s)));
    return out;
}

glm::dvec3 colourFromPicked(const std::array<int, 3>& rgb8, double scale) {
    glm::dvec3 c;
    for (int i = 0; i < 3; ++i) c[i] = scale * srgbDecode(std::clamp(rgb8[size_t(i)], 0, 255) / 255.0);
    return c;
}

}  // namespace envy::nodes
