#pragma once
/// \file Embree ray tracing over a Scene: first hits and occlusion, single and streamed.
#include <cstdint>
#include <memory>
#include <span>

#include "core/scene/scene.h"

namespace envy {

struct Hit {
    bool valid = false;
    float t = 0;
    Vec3 position{0};
    Vec3 shadingNormal{0};   ///< interpolated, unit, facing the ray origin's side
    Vec3 geometricNormal{0}; ///< unit, facing the ray origin's side
    uint32_t triangle = 0;
    uint32_t material = 0;
};

struct Ray {
    Vec3 origin;
    Vec3 direction;  ///< unit
    float tnear = 0;
    float tfar = 1e30f;
};

/// How the rays of one occludedStream() call relate, for Embree's traversal choice.
enum class StreamHint {
    Coherent,    ///< similar origins *and* directions (camera-ray-like bundles)
    Incoherent,  ///< spread directions, e.g. one point towards every light texel
};

/// Owns an Embree device and a committed BVH of the scene's triangles. Thread-safe
/// for queries after construction.
class RayTracer {
public:
    /// Builds the BVH. \p scene is referenced, not copied: it must outlive the tracer.
    explicit RayTracer(const Scene& scene);
    /// A temporary scene would dangle: keep the Scene in a variable first.
    explicit RayTracer(Scene&&) = delete;
    ~RayTracer();
    RayTracer(const RayTracer&) = delete;
    RayTracer& operator=(const RayTracer&) = delete;

    Hit intersect(const Ray& ray) const;
    bool occluded(const Ray& ray) const;
    /// Occlusion of many rays at once through Embree's stream API (rtcOccluded1M);
    /// out[i] = 1 if ray i is blocked, else 0. Fastest path for transport precompute.
    /// Uses StreamHint::Incoherent (fastest for one point towards all cube texels, as
    /// measured). Any number of rays; \p out needs at least rays.size() entries.
    void occludedStream(std::span<const Ray> rays, std::span<uint8_t> out) const;
    /// As above with an explicit coherence hint (RTC_INTERSECT_CONTEXT_FLAG_*).
    void occludedStream(std::span<const Ray> rays, std::span<uint8_t> out, StreamHint hint) const;

    const Scene& scene() const { return scene_; }

private:
    struct Impl;
    const Scene& scene_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace envy
