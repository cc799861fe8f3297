#include "core/util/math.h"

#include <algorithm>
#include <cmath>

namespace envy {

Mat3 eulerXyzDegrees(const Vec3& degrees) {
    const Vec3 r = glm::radians(degrees);
    const float cx = std::cos(r.x), sx = std::sin(r.x);
    const float cy = std::cos(r.y), sy = std::sin(r.y);
    const float cz = std::cos(r.z), sz = std::sin(r.z);
    // glm is column-major: Mat3(c0, c1, c2).
    const Mat3 rx(1, 0, 0, 0, cx, sx, 0, -sx, cx);
    const Mat3 ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy);
    const Mat3 rz(cz, sz, 0, -sz, cz, 0, 0, 0, 1);
    return rz * ry * rx;
}

Vec3 eulerXyzDegreesOf(const Mat3& r) {
    // R = Rz·Ry·Rx has row 2 = (−sy, sx·cy, cx·cy) and column 0 = (cy·cz, cy·sz, −sy);
    // glm indexes r[column][row]. y from atan2 (not asin), which stays accurate near ±90°.
    const float cy = std::hypot(r[0][0], r[0][1]);
    const float y = std::atan2(-r[0][2], cy);
    float x, z;
    if (cy > 1e-6f) {
        x = std::atan2(r[1][2], r[2][2]);
        z = std::atan2(r[0][1], r[0][0]);
    } else {  // cy = 0: only x ± z is defined; take z = 0, then R's (1,1) = cx, (1,2) = −sx
        x = std::atan2(-r[2][1], r[1][1]);
        z = 0.0f;
    }
    return glm::degrees(Vec3(x, y, z));
}

Quat minimalRotation(const Vec3& from, const Vec3& to) {
    const Vec3 a = glm::normalize(from), b = glm::normalize(to);
    const float d = glm::dot(a, b);
    if (d > 1.0f - 1e-7f) return Quat(1, 0, 0, 0);
    if (d < -1.0f + 1e-7f) {
        // Opposite: any axis perpendicular to a works; pick the most stable one.
        Vec3 axis = glm::cross(std::abs(a.x) < 0.9f ? Vec3(1, 0, 0) : Vec3(0, 1, 0), a);
        return glm::angleAxis(kPi, glm::normalize(axis));
    }
    const Vec3 axis = glm::cross(a, b);
    const float s = std::sqrt((1.0f + d) * 2.0f);
    return glm::normalize(Quat(s * 0.5f, axis.x / s, axis.y / s, axis.z / s));
}

}  // namespace envy
