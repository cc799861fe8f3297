#include "core/scene/raytracer.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/util/error.h"

namespace envy {

namespace {

const char* embreeErrorName(RTCError e) {
    switch (e) {
        case RTC_ERROR_NONE:
            return "no error";
        case RTC_ERROR_INVALID_ARGUMENT:
            return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION:
            return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY:
            return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU:
            return "unsupported CPU";
        case RTC_ERROR_CANCELLED:
            return "cancelled";
        default:
            return "unknown error";
    }
}

void check(RTCDevice device, const char* what) {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE) throw Error("embree", std::string(what) + ": " + embreeErrorName(e));
}

RTCRay toRtc(const Ray& r) {
    RTCRay q;
    q.org_x = r.origin.x;
    q.org_y = r.origin.y;
    q.org_z = r.origin.z;
    q.tnear = r.tnear;
    q.dir_x = r.direction.x;
    q.dir_y = r.direction.y;
    q.dir_z = r.direction.z;
    q.time = 0.0f;
    q.tfar = r.tfar;
    q.mask = 0xFFFFFFFFu;
    q.id = 0;
    q.flags = 0;
    return q;
}

/// Embree asks for flush-to-zero and denormals-are-zero for speed (its manual, "Performance
/// Recommendations"); callers' threads are TBB workers we do not own, so set the MXCSR
/// for the duration of a stream call and put it back after.
class ScopedFtzDaz {
public:
    ScopedFtzDaz() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
    ~ScopedFtzDaz() { _mm_setcsr(saved_); }

private:
    unsigned saved_;
};

}  // namespace

struct RayTracer::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;

    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

RayTracer::RayTracer(const Scene& scene) : scene_(scene), impl_(std::make_unique<Impl>()) {
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device)
        throw Error("embree",
                    std::string("cannot create device: ") + embreeErrorName(rtcGetDeviceError(nullptr)));
    impl_->scene = rtcNewScene(impl_->device);
    check(impl_->device, "cannot create scene");
    // ROBUST: watertight traversal, so shadow rays do not leak through shared edges of
    // the meshes' triangles (light would bleed into shadows as speckles).
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
    // The BVH is built once per scene and traced ~10⁸ times by the precompute: a
    // higher-quality build costs a fraction of a second and pays back in traversal.
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);

    if (!scene.triangles.empty()) {
        RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        // Copied into Embree-owned buffers: they come with the tail padding Embree's
        // SIMD vertex loads need, which a std::vector<Vec3> does not guarantee.
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), scene.positions.size()));
        auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), scene.triangles.size()));
        check(impl_->device, "cannot allocate geometry buffers");
        for (size_t i = 0; i < scene.positions.size(); ++i) {
            v[3 * i + 0] = scene.positions[i].x;
            v[3 * i + 1] = scene.positions[i].y;
            v[3 * i + 2] = scene.positions[i].z;
        }
        for (size_t i = 0; i < scene.triangles.size(); ++i) {
            idx[3 * i + 0] = scene.triangles[i].x;
            idx[3 * i + 1] = scene.triangles[i].y;
            idx[3 * i + 2] = scene.triangles[i].z;
        }
        rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
        rtcCommitGeometry(geom);
        rtcAttachGeometryByID(impl_->scene, geom, 0);
        rtcReleaseGeometry(geom);
        check(impl_->device, "cannot build geometry");
    }
    rtcCommitScene(impl_->scene);
    check(impl_->device, "cannot build the BVH");
}

RayTracer::~RayTracer() = default;

Hit RayTracer::intersect(const Ray& ray) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    rh.ray = toRtc(ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &ctx, &rh);

    Hit hit;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
    const uint32_t t = rh.hit.primID;
    const glm::uvec3 tri = scene_.triangles[t];
    const Vec3 &p0 = scene_.positions[tri.x], &p1 = scene_.positions[tri.y], &p2 = scene_.positions[tri.z];
    const float u = rh.hit.u, v = rh.hit.v, w = 1.0f - u - v;  // Embree: p = w·p0 + u·p1 + v·p2

    hit.valid = true;
    hit.t = rh.ray.tfar;
    hit.triangle = t;
    hit.material = scene_.triangleMaterial[t];
    // The barycentric point lies on the triangle to float precision, unlike origin + t·dir
    // for distant origins, which keeps secondary-ray offsets small.
    hit.position = w * p0 + u * p1 + v * p2;

    Vec3 ng = glm::cross(p1 - p0, p2 - p0);
    const float ngLen = glm::length(ng);
    ng = ngLen > 0 ? ng / ngLen : -ray.direction;
    if (glm::dot(ng, ray.direction) > 0) ng = -ng;
    hit.geometricNormal = ng;

    Vec3 ns = w * scene_.normals[tri.x] + u * scene_.normals[tri.y] + v * scene_.normals[tri.z];
    const float nsLen = glm::length(ns);
    ns = nsLen > 0 ? ns / nsLen : ng;
    // The shading normal is put on the geometric normal's side (not tested against the ray
    // on its own): near silhouettes an interpolated normal can face away from the viewer
    // while the surface faces it, and flipping it there would shade the wrong side.
    if (glm::dot(ns, ng) < 0) ns = -ns;
    hit.shadingNormal = ns;
    return hit;
}

bool RayTracer::occluded(const Ray& ray) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = toRtc(ray);
    rtcOccluded1(impl_->scene, &ctx, &r);
    // Embree marks an occluded ray by setting tfar to −∞.
    return r.tfar < 0.0f && std::isinf(r.tfar);
}

void RayTracer::occludedStream(std::span<const Ray> rays, std::span<uint8_t> out) const {
    // Measured on bunny00 + ground, hemisphere rays from visible points (one point towards
    // all cube texels per call): Embree's incoherent stream mode traces these 1.2–1.6×
    // faster than its coherent mode, whose ray packets assume similar directions.
    occludedStream(rays, out, StreamHint::Incoherent);
}

void RayTracer::occludedStream(std::span<const Ray> rays, std::span<uint8_t> out, StreamHint hint) const {
    if (out.size() < rays.size())
        throw Error("RayTracer::occludedStream", "output span holds " + std::to_string(out.size()) + " for " +
                                                     std::to_string(rays.size()) + " rays");
    if (rays.empty()) return;
    ScopedFtzDaz ftz;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = hint == StreamHint::Coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                             : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    // A per-thread staging buffer in Embree's layout (RTCRay is 16-byte aligned, which
    // std::vector honours in C++17): no allocation per call once warm.
    thread_local std::vector<RTCRay> buf;
    constexpr size_t kChunk = 8192;
    for (size_t first = 0; first < rays.size(); first += kChunk) {
        const size_t n = std::min(kChunk, rays.size() - first);
        if (buf.size() < n) buf.resize(n);
        for (size_t i = 0; i < n; ++i) buf[i] = toRtc(rays[first + i]);
        rtcOccluded1M(impl_->scene, &ctx, buf.data(), unsigned(n), sizeof(RTCRay));
        for (size_t i = 0; i < n; ++i) out[first + i] = buf[i].tfar < 0.0f && std::isinf(buf[i].tfar) ? 1 : 0;
    }
}

}  // namespace envy
