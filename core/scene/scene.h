#pragma once
/// \file A scene: triangle meshes with modified-Phong materials and a pinhole camera.
///
/// Loaded from an `envylight-scene` JSON file (docs/scene-format.md) by loadScene(), at one
/// frame of its animation (core/scene/scene_description.h). Everything is flattened to
/// world-space triangles at that frame, so the ray tracer and the transport precompute see
/// one simple structure.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/util/math.h"

namespace envy {

/// Modified Phong BRDF (Lafortune & Willems 1994):
/// ρ(ωi → ωo) = kd/π + ks·(n+2)/(2π)·cosⁿα, α the angle between ωi and the mirror
/// direction of ωo about the normal. Energy-conserving for kd + ks ≤ 1.
struct Material {
    Rgb kd{0.5f};
    Rgb ks{0.0f};
    float exponent = 1.0f;

    /// ρ for unit \p wi (towards the light), \p wo (towards the viewer), normal \p n.
    Rgb eval(const Vec3& wi, const Vec3& wo, const Vec3& n) const;
    /// Mean albedo used for the paper's ε = 0.2·L̄·ρ̄: average(kd + ks).
    float albedo() const;
};

/// Pinhole camera. Pixel (x, y), (0,0) top-left, looks through
/// eye + forward + ((x+½)/w·2−1)·tan(fov/2)·aspect·right − ((y+½)/h·2−1)·tan(fov/2)·up.
struct Camera {
    Vec3 eye{0, 0, 4};
    Vec3 target{0, 0, 0};
    Vec3 up{0, 1, 0};
    float fovYDeg = 30.0f;
    int width = 256;
    int height = 256;

    /// Unit direction of the ray through image-plane point (px, py) in pixel units.
    Vec3 rayDirection(float px, float py) const;
    /// Image-plane point (pixel units) a world point projects to; false if behind.
    bool project(const Vec3& p, Vec2* pixel) const;
};

/// Settings of the transport precompute, part of the scene file.
struct TransportSettings {
    int lightFaceRes = 32;     ///< N: the light is 6·N² cube texels
    int samplesPerPixel = 9;   ///< stratified sub-pixel samples (a square number)
};

/// Axis-aligned bounding box; empty (lo > hi) until a point is added.
struct Bounds {
    Vec3 lo{std::numeric_limits<float>::infinity()};
    Vec3 hi{-std::numeric_limits<float>::infinity()};
    bool empty() const { return !(lo.x <= hi.x); }
    Vec3 centre() const { return (lo + hi) * 0.5f; }
    Vec3 size() const { return hi - lo; }
};

/// One named object, flattened to world space.
struct SceneObject {
    std::string name;
    uint32_t firstTriangle = 0;
    uint32_t triangleCount = 0;
    uint32_t materialId = 0;
};

class SceneDescription;

/// A scene at one frame.
struct Scene {
    std::string path;          ///< the file it was loaded from ("" if built in code)
    int frame = 1;             ///< the frame it was evaluated at (1 if built in code)
    /// The parsed file (animation curves, object-space meshes) this scene was evaluated from,
    /// so that other frames are made without reading any file again; null if built in code.
    /// Not part of contentHash(): two frames that look the same share one transport.
    std::shared_ptr<const SceneDescription> description;
    Camera camera;
    TransportSettings transport;
    std::vector<Material> materials;
    std::vector<SceneObject> objects;

    // World-space triangle soup; normals are per-vertex (smooth) and unit.
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<glm::uvec3> triangles;
    std::vector<uint32_t> triangleMaterial;  ///< material index per triangle

    /// 64-bit hash of everything that changes transport: geometry, materials, camera,
    /// transport settings (not the file path, nor the frame), for cache keys. Equal for two
    /// frames of an animation where nothing differs, different where the geometry or the
    /// camera moved.
    uint64_t contentHash() const;
    /// Mean albedo ρ̄ over objects, weighted by triangle area.
    float meanAlbedo() const;
    /// World-space bounding box of all vertices (to scale ray offsets, frame cameras).
    Bounds bounds() const;
};

/// Appends a mesh (object-space positions; normals computed if \p normals is empty)
/// under transform \p toWorld, as one object with material \p material.
void addMesh(Scene& scene, const std::string& name, const std::vector<Vec3>& positions,
             const std::vector<glm::uvec3>& triangles, const std::vector<Vec3>& normals,
             const glm::mat4& toWorld, const Material& material);

}  // namespace envy
