#include "core/scene/primitives.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace envy {

ShapeMesh makePlane(float size) {
    const float h = 0.5f * size;
    ShapeMesh m;
    m.positions = {{-h, 0, -h}, {-h, 0, h}, {h, 0, h}, {h, 0, -h}};
    m.normals.assign(4, Vec3(0, 1, 0));
    // cross(p1 − p0, p2 − p0) = (0, 4h², 0): counter-clockwise seen from +Y.
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

ShapeMesh makeSphere(float radius, int segments) {
    segments = std::max(segments, 3);
    const int stacks = std::max(segments / 2, 2);
    ShapeMesh m;
    // Vertex 0 is the north pole (+Y), then stacks−1 rings of `segments` vertices from
    // north to south, then the south pole.
    m.normals.push_back(Vec3(0, 1, 0));
    for (int s = 1; s < stacks; ++s) {
        const double theta = kPiD * s / stacks;
        for (int k = 0; k < segments; ++k) {
            const double phi = 2.0 * kPiD * k / segments;
            m.normals.push_back(Vec3(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                                     float(-std::sin(theta) * std::sin(phi))));
        }
    }
    m.normals.push_back(Vec3(0, -1, 0));
    m.positions.reserve(m.normals.size());
    for (const Vec3& n : m.normals) m.positions.push_back(radius * n);

    const uint32_t south = uint32_t(m.normals.size() - 1);
    auto ring = [segments](int s, int k) { return uint32_t(1 + (s - 1) * segments + (k % segments)); };
    // φ grows counter-clockwise seen from +Y (z = −sin φ), so (pole, k, k+1) faces out.
    for (int k = 0; k < segments; ++k) m.triangles.emplace_back(0u, ring(1, k), ring(1, k + 1));
    for (int s = 1; s + 1 < stacks; ++s)
        for (int k = 0; k < segments; ++k) {
            const uint32_t a = ring(s, k), b = ring(s, k + 1), c = ring(s + 1, k), d = ring(s + 1, k + 1);
            m.triangles.emplace_back(a, c, d);
            m.triangles.emplace_back(a, d, b);
        }
    for (int k = 0; k < segments; ++k)
        m.triangles.emplace_back(south, ring(stacks - 1, k + 1), ring(stacks - 1, k));
    return m;
}

glm::mat4 composeTransform(const Vec3& scale, const Vec3& rotateDeg, const Vec3& translate) {
    glm::mat4 m(eulerXyzDegrees(rotateDeg));
    m[0] *= scale.x;
    m[1] *= scale.y;
    m[2] *= scale.z;
    m[3] = glm::vec4(translate, 1.0f);
    return m;
}

glm::mat4 fitTransform(const std::vector<Vec3>& positions, float size) {
    if (positions.empty()) return glm::mat4(1.0f);
    Vec3 lo = positions[0], hi = positions[0];
    for (const Vec3& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const Vec3 extent = hi - lo;
    const float side = std::max({extent.x, extent.y, extent.z});
    if (!(side > 0.0f)) return glm::mat4(1.0f);
    const float s = size / side;
    const Vec3 centre = 0.5f * (lo + hi);
    glm::mat4 m(s);
    m[3] = glm::vec4(-s * centre, 1.0f);
    return m;
}

void addShape(Scene& scene, const std::string& name, const ShapeMesh& shape, const glm::mat4& toWorld,
              const Material& material) {
    addMesh(scene, name, shape.positions, shape.triangles, shape.normals, toWorld, material);
}

}  // namespace envy
