#include "core/envmap/map_projection.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/envmap/convert.h"
#include "core/envmap/latlong.h"
#include "core/util/error.h"

namespace envy {

const char* toString(MapProjection p) { return p == MapProjection::LatLong ? "latlong" : "hemispheres"; }

MapProjection parseMapProjection(const std::string& s, const std::string& where) {
    if (s == "latlong") return MapProjection::LatLong;
    if (s == "hemispheres") return MapProjection::Hemispheres;
    throw Error(where, "unknown map projection '" + s + "' (choose latlong or hemispheres)");
}

Vec3 hemisphereDirection(float u, float v, bool top) {
    const float r = std::sqrt(u * u + v * v);
    const float theta = r * kPi * 0.5f;
    const float sr = r > 0 ? std::sin(theta) / r : 0.0f;
    return top ? Vec3(u * sr, std::cos(theta), v * sr) : Vec3(u * sr, -std::cos(theta), -v * sr);
}

std::optional<Vec3> MapLayout::direction(Vec2 p) const {
    if (!(p.x >= 0 && p.y >= 0 && p.x <= float(width()) && p.y <= float(height()))) return std::nullopt;
    if (projection == MapProjection::LatLong) return LatLongMap::direction(p.x, p.y, width(), height());
    const bool top = p.x < float(size);
    const float u = (top ? p.x : p.x - float(size)) / float(size) * 2 - 1;
    const float v = p.y / float(size) * 2 - 1;
    if (u * u + v * v > 1) return std::nullopt;
    return hemisphereDirection(u, v, top);
}

std::optional<Vec2> MapLayout::position(const Vec3& d) const {
    const float len = glm::length(d);
    if (!(len > 0)) return std::nullopt;
    const Vec3 n = d / len;
    if (projection == MapProjection::LatLong) return LatLongMap::pixelPosition(n, width(), height());
    // Inverse of hemisphereDirection(): θ from the pole, then the (u, v) direction.
    const bool top = n.y >= 0;
    const float theta = std::acos(std::clamp(top ? n.y : -n.y, -1.0f, 1.0f));
    const float r = theta / (kPi * 0.5f);
    const float h = std::sqrt(n.x * n.x + n.z * n.z);
    const float u = h > 0 ? r * n.x / h : 0.0f;
    const float v = h > 0 ? r * (top ? n.z : -n.z) / h : 0.0f;
    const float s = float(size);
    return Vec2((u + 1) * 0.5f * s + (top ? 0.0f : s), (v + 1) * 0.5f * s);
}

Vec2 azimuthElevation(const Vec3& dir) {
    const Vec3 n = glm::normalize(dir);
    const float el = std::asin(std::clamp(n.y, -1.0f, 1.0f));
    const float az = (n.x == 0 && n.z == 0) ? 0.0f : std::atan2(n.x, n.z);
    return Vec2(glm::degrees(az), glm::degrees(el));
}

ImageRgb projectMap(const CubeMap& src, const MapLayout& layout) {
    if (layout.size < 1) throw Error("map view", "the size must be at least 1 pixel, got " + std::to_string(layout.size));
    if (layout.projection == MapProjection::Hemispheres) return hemispheres(src, layout.size);
    return cubeToLatLong(src, layout.size).image();
}

}  // namespace envy
