#pragma once
/// \file Small vector types shared by every module.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace envy {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using DVec3 = glm::dvec3;
using Mat3 = glm::mat3;
using Quat = glm::quat;
/// Linear RGB radiance (scene-referred, no transfer function).
using Rgb = glm::vec3;

constexpr float kPi = 3.14159265358979323846f;
constexpr double kPiD = 3.14159265358979323846;

/// Rec. 709 / sRGB-primaries luminance.
inline float luminance(const Rgb& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

/// Mean of the three channels (the paper's per-channel "intensity").
inline float average(const Rgb& c) { return (c.r + c.g + c.b) * (1.0f / 3.0f); }

/// Rotation from XYZ Euler angles in degrees, applied X first, then Y, then Z
/// (so R = Rz · Ry · Rx), as the scene format's "rotate_deg" and `--rotate-deg`.
Mat3 eulerXyzDegrees(const Vec3& degrees);
/// Angles that eulerXyzDegrees turns into \p rotation: y in [−90, 90], x and z in
/// (−180, 180]; at y = ±90 (gimbal lock) z is 0.
Vec3 eulerXyzDegreesOf(const Mat3& rotation);

/// The minimal rotation taking unit vector \p from onto unit vector \p to.
Quat minimalRotation(const Vec3& from, const Vec3& to);

}  // namespace envy
