#include "core/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/util/error.h"
#include "core/util/hash.h"

namespace envy {

// ---------------------------------------------------------------------------------------
// Material

Rgb Material::eval(const Vec3& wi, const Vec3& wo, const Vec3& n) const {
    // Lafortune & Willems' modified Phong, the model of the paper's scenes (§5): the lobe is centred on the
    // mirror direction of ωo, r = 2(n·ωo)n − ωo, and cos α = ωi·r. The (n+2)/(2π) factor normalises the lobe
    // so that at normal incidence ∫ ρ_s cos θ dω → ks as n grows (it is ≤ ks for any n),
    // which is what keeps kd + ks ≤ 1 energy-conserving. No hemisphere test here: the
    // caller's max(0, ω·n) factor of the transport (§3) does that.
    Rgb rho = kd * (1.0f / kPi);
    if (ks.r > 0.0f || ks.g > 0.0f || ks.b > 0.0f) {
        const Vec3 r = 2.0f * glm::dot(n, wo) * n - wo;
        const float cosAlpha = glm::dot(wi, r);
        if (cosAlpha > 0.0f) {
            const float lobe =
                (exponent + 2.0f) / (2.0f * kPi) * std::pow(std::min(cosAlpha, 1.0f), exponent);
            rho += ks * lobe;
        }
    }
    return rho;
}

float Material::albedo() const { return average(kd + ks); }

// ---------------------------------------------------------------------------------------
// Camera

namespace {

/// Orthonormal camera frame; `up` is re-orthogonalised against the viewing direction.
struct CameraFrame {
    Vec3 forward, right, up;
    float tanHalf, aspect;
};

CameraFrame frameOf(const Camera& c) {
    CameraFrame f;
    Vec3 fwd = c.target - c.eye;
    f.forward = glm::length(fwd) > 0 ? glm::normalize(fwd) : Vec3(0, 0, -1);
    Vec3 r = glm::cross(f.forward, c.up);
    if (glm::length(r) < 1e-6f) {
        // up parallel to the view direction (the loader refuses it; code-built cameras
        // get a deterministic fallback rather than NaNs).
        r = glm::cross(f.forward, std::abs(f.forward.y) < 0.9f ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
    }
    f.right = glm::normalize(r);
    f.up = glm::cross(f.right, f.forward);
    f.tanHalf = std::tan(glm::radians(c.fovYDeg) * 0.5f);
    f.aspect = c.height > 0 ? float(c.width) / float(c.height) : 1.0f;
    return f;
}

}  // namespace

Vec3 Camera::rayDirection(float px, float py) const {
    const CameraFrame f = frameOf(*this);
    const float sx = (px / float(width) * 2.0f - 1.0f) * f.tanHalf * f.aspect;
    const float sy = (py / float(height) * 2.0f - 1.0f) * f.tanHalf;
    return glm::normalize(f.forward + sx * f.right - sy * f.up);
}

bool Camera::project(const Vec3& p, Vec2* pixel) const {
    const CameraFrame f = frameOf(*this);
    const Vec3 d = p - eye;
    const float z = glm::dot(d, f.forward);
    if (z <= 0.0f) return false;
    const float sx = glm::dot(d, f.right) / (z * f.tanHalf * f.aspect);
    const float sy = -glm::dot(d, f.up) / (z * f.tanHalf);
    if (pixel) *pixel = Vec2((sx + 1.0f) * 0.5f * float(width), (sy + 1.0f) * 0.5f * float(height));
    return true;
}

// ---------------------------------------------------------------------------------------
// Scene

uint64_t Scene::contentHash() const {
    Hasher h;
    h.str("envy-scene-v1");
    auto vecs = [&h](const auto& v) {
        const uint64_t n = v.size();
        h.pod(n);
        if (n) h.bytes(v.data(), n * sizeof(v[0]));
    };
    vecs(positions);
    vecs(normals);
    vecs(triangles);
    vecs(triangleMaterial);
    h.pod(uint64_t(materials.size()));
    for (const Material& m : materials) h.pod(m.kd).pod(m.ks).pod(m.exponent);
    h.pod(camera.eye).pod(camera.target).pod(camera.up).pod(camera.fovYDeg);
    h.pod(camera.width).pod(camera.height);
    h.pod(transport.lightFaceRes).pod(transport.samplesPerPixel);
    return h.digest();
}

float Scene::meanAlbedo() const {
    double num = 0.0, den = 0.0;
    for (size_t t = 0; t < triangles.size(); ++t) {
        const glm::uvec3& tri = triangles[t];
        const double area = 0.5 * glm::length(glm::cross(positions[tri.y] - positions[tri.x],
                                                         positions[tri.z] - positions[tri.x]));
        num += area * materials[triangleMaterial[t]].albedo();
        den += area;
    }
    return den > 0.0 ? float(num / den) : 0.0f;
}

Bounds Scene::bounds() const {
    Bounds b;
    for (const Vec3& p : positions) {
        b.lo = glm::min(b.lo, p);
        b.hi = glm::max(b.hi, p);
    }
    return b;
}

void addMesh(Scene& scene, const std::string& name, const std::vector<Vec3>& positions,
             const std::vector<glm::uvec3>& triangles, const std::vector<Vec3>& normals,
             const glm::mat4& toWorld, const Material& material) {
    if (!normals.empty() && normals.size() != positions.size())
        throw Error(name, std::to_string(normals.size()) + " normals for " +
                              std::to_string(positions.size()) + " vertices");
    const uint32_t nv = uint32_t(positions.size());
    for (size_t t = 0; t < triangles.size(); ++t) {
        const glm::uvec3& tri = triangles[t];
        if (tri.x >= nv || tri.y >= nv || tri.z >= nv)
            throw Error(name, "triangle " + std::to_string(t) + " refers to a vertex beyond the " +
                                  std::to_string(nv) + " given");
    }
    if (scene.positions.size() + positions.size() > std::numeric_limits<uint32_t>::max())
        throw Error(name, "too many vertices in the scene");

    const uint32_t base = uint32_t(scene.positions.size());
    const uint32_t materialId = uint32_t(scene.materials.size());
    scene.materials.push_back(material);

    SceneObject obj;
    obj.name = name;
    obj.firstTriangle = uint32_t(scene.triangles.size());
    obj.triangleCount = uint32_t(triangles.size());
    obj.materialId = materialId;
    scene.objects.push_back(obj);

    scene.positions.reserve(scene.positions.size() + positions.size());
    for (const Vec3& p : positions) scene.positions.push_back(Vec3(toWorld * glm::vec4(p, 1.0f)));

    scene.triangles.reserve(scene.triangles.size() + triangles.size());
    for (const glm::uvec3& tri : triangles) scene.triangles.push_back(tri + glm::uvec3(base));
    scene.triangleMaterial.insert(scene.triangleMaterial.end(), triangles.size(), materialId);

    scene.normals.resize(scene.positions.size(), Vec3(0));
    Vec3* out = scene.normals.data() + base;
    if (!normals.empty()) {
        // Normals are covectors: they map by the inverse transpose of the linear part.
        const Mat3 nm = glm::transpose(glm::inverse(Mat3(toWorld)));
        for (size_t i = 0; i < normals.size(); ++i) {
            const Vec3 n = nm * normals[i];
            const float len = glm::length(n);
            out[i] = len > 0 ? n / len : Vec3(0, 1, 0);
        }
        return;
    }
    // Smooth normals in world space (so non-uniform scales shade right): the sum of the
    // incident faces' unnormalised normals, i.e. weighted by their area.
    const Vec3* wp = scene.positions.data() + base;
    for (const glm::uvec3& tri : triangles) {
        const Vec3 fn = glm::cross(wp[tri.y] - wp[tri.x], wp[tri.z] - wp[tri.x]);
        out[tri.x] += fn;
        out[tri.y] += fn;
        out[tri.z] += fn;
    }
    for (uint32_t i = 0; i < nv; ++i) {
        const float len = glm::length(out[i]);
        // An unreferenced vertex or one only on degenerate faces: any unit vector will
        // do, no ray can hit it with a non-zero weight.
        out[i] = len > 0 ? out[i] / len : Vec3(0, 1, 0);
    }
}

}  // namespace envy
