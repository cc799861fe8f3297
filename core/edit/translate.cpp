#include "core/edit/translate.h"

#include <sstream>

#include "core/edit/stroke_transport.h"
#include "core/edit/warp.h"
#include "core/util/error.h"

namespace envy {

namespace {

/// Intersections followed along one reference ray (a closed occluder gives two).
constexpr int kMaxIntersectionsPerRay = 16;

std::string formatDir(const Vec3& d) {
    std::ostringstream s;
    s.precision(3);
    s << "(" << d.x << ", " << d.y << ", " << d.z << ")";
    return s.str();
}

TranslationResult rotateBy(const Layers& layers, LayerTarget target, const Vec3& from, const Vec3& to) {
    TranslationResult r;
    r.from = from;
    r.to = to;
    r.rotation = glm::mat3_cast(minimalRotation(from, to));  // §3.2: the minimal rotation ω_r → ω_t
    r.layers = layers;
    r.layers.layer(target) = rotateMap(layers.layer(target), r.rotation);
    return r;
}

}  // namespace

TranslationResult translateHighlight(const Layers& layers, const TransportSource& transport,
                                     const StrokeSet& strokes, LayerTarget target, ProgressFn progress,
                                     const Camera* camera) {
    const int w = transport.width(), h = transport.height();
    const std::vector<uint32_t> ref = rasterizeGroup(strokes, "reference", w, h);
    const std::vector<uint32_t> tgt = rasterizeGroup(strokes, "target", w, h);
    const int m = layers.layer(target).faceRes();
    auto half = [&](double offset) -> ProgressFn {
        if (!progress) return {};
        return [&progress, offset](double f) { return progress(offset + 0.5 * f); };
    };
    return translateHighlight(layers,
                              averageTransport(transport, ref, m, half(0), camera, groupWhere(strokes, "reference")),
                              averageTransport(transport, tgt, m, half(0.5), camera, groupWhere(strokes, "target")),
                              target);
}

TranslationResult translateHighlight(const Layers& layers, const StrokeTransport& reference,
                                     const StrokeTransport& target, LayerTarget layer) {
    // §3.2: ω_r, ω_t = directions of maximum average transport of the two strokes.
    const int m = layers.layer(layer).faceRes();
    if (reference.density.faceRes() != m || target.density.faceRes() != m)
        throw Error("translate-highlight", "stroke transports at face resolution " +
                                               std::to_string(reference.density.faceRes()) + "/" +
                                               std::to_string(target.density.faceRes()) + ", the layer at " +
                                               std::to_string(m));
    return rotateBy(layers, layer, maxTransportDirection(reference.density), maxTransportDirection(target.density));
}

TranslationResult translateShadow(const Layers& layers, const TransportSource& transport,
                                  const RayTracer& tracer, const StrokeSet& strokes, LayerTarget target) {
    const char* where = "translate-shadow";
    const CubeMap& layer = layers.layer(target);
    if (luminance(layer.integral()) <= 0)
        throw Error(where, std::string("the ") + toString(target) + " layer is black");
    const int w = transport.width(), h = transport.height();
    const std::vector<uint32_t> ref = rasterizeGroup(strokes, "reference", w, h);
    const std::vector<uint32_t> tgt = rasterizeGroup(strokes, "target", w, h);
    const Bounds bounds = tracer.scene().bounds();
    const float diameter = bounds.empty() ? 1.0f : std::max(1e-6f, glm::length(bounds.size()));
    const float far = 2.0f * diameter;      // start of the rays, outside the scene
    const float offset = 1e-4f * diameter;  // self-intersection guard

    // §3.2: "the pivot point is computed as the average location of the scene
    // intersections corresponding to all points in the reference. We compute these
    // intersections by shooting rays from the direction of maximum intensity of the
    // foreground layer toward each point in the reference." Every intersection along
    // the ray before the point counts — where it enters and where it leaves each
    // occluder — so the pivot sits inside the occluder, near the middle of its chords,
    // rather than on its lit surface (which would move a thick occluder's shadow off
    // target by a fraction of its size).
    const Vec3 light = layer.brightestDirection();
    TranslationResult r;
    DVec3 pivotSum(0);
    size_t intersections = 0;
    std::vector<Vec3> refPoints;
    for (uint32_t p : ref) {
        const PixelSample& s = transport.pixel(p);
        if (!s.hit) {  // sees the map: no scene point to shadow
            ++r.referenceMissed;
            continue;
        }
        refPoints.push_back(s.position);
        const Vec3 origin = s.position + light * far;
        float t = 0;
        bool blocked = false;
        for (int step = 0; step < kMaxIntersectionsPerRay; ++step) {
            const Hit hit = tracer.intersect(Ray{origin, -light, t, far - offset});
            if (!hit.valid) break;
            pivotSum += DVec3(hit.position);
            ++intersections;
            blocked = true;
            t = hit.t + offset;
        }
        if (blocked) ++r.occluderHits;
    }
    if (refPoints.empty())
        throw Error(groupWhere(strokes, "reference"),
                    "none of the " + std::to_string(ref.size()) +
                        " pixels the strokes cover sees the scene (they see the environment map behind it): draw "
                        "them on the shadow");
    if (r.occluderHits == 0)
        throw Error(where,
                    "the reference stroke is not in a shadow of the " + std::string(toString(target)) +
                        " layer's brightest direction " + formatDir(light) +
                        ": rays from it reach the stroke's points unblocked (select the shadow first)");
    r.pivot = Vec3(pivotSum / double(intersections));

    // ω_r, ω_t: mean directions from the reference and target points through the pivot.
    auto meanDirection = [&](const std::vector<Vec3>& points) {
        Vec3 sum(0);
        for (const Vec3& x : points)
            if (glm::length(r.pivot - x) > offset) sum += glm::normalize(r.pivot - x);
        return glm::length(sum) > 0 ? glm::normalize(sum) : Vec3(0);
    };
    std::vector<Vec3> tgtPoints, tgtNormals;
    size_t targetMissed = 0;
    for (uint32_t p : tgt) {
        const PixelSample& s = transport.pixel(p);
        if (!s.hit) {
            ++targetMissed;
            continue;
        }
        tgtPoints.push_back(s.position);
        tgtNormals.push_back(s.normal);
    }
    if (tgtPoints.empty())
        throw Error(groupWhere(strokes, "target"),
                    "impossible target: none of the " + std::to_string(tgt.size()) +
                        " pixels the strokes cover sees the scene, so no shadow can fall there");
    const Vec3 from = meanDirection(refPoints), to = meanDirection(tgtPoints);
    if (glm::length(from) == 0 || glm::length(to) == 0)
        throw Error(where, "impossible target: the strokes' points coincide with the pivot");

    // The target must face the moved light, and the occluder must stand between them.
    float facing = 0;
    for (const Vec3& n : tgtNormals) facing += glm::dot(n, to);
    if (facing <= 0)
        throw Error(where,
                    "impossible target: the target surface faces away from the direction " + formatDir(to) +
                        " the light would have to come from (§3.2: no rotation of the map can move the "
                        "shadow there)");
    TranslationResult moved = rotateBy(layers, target, from, to);
    const Vec3 newLight = moved.rotation * light;
    size_t blocked = 0;
    for (size_t i = 0; i < tgtPoints.size(); ++i) {
        const Vec3 n = glm::dot(tgtNormals[i], newLight) >= 0 ? tgtNormals[i] : -tgtNormals[i];
        if (tracer.occluded(Ray{tgtPoints[i] + n * offset, newLight, 0.0f, far})) ++blocked;
    }
    moved.pivot = r.pivot;
    moved.occluderHits = r.occluderHits;
    moved.referencePixels = ref.size();
    moved.targetPixels = tgt.size();
    moved.referenceMissed = r.referenceMissed;
    moved.targetMissed = targetMissed;
    moved.targetOccluded = float(blocked) / float(tgtPoints.size());
    if (blocked == 0)
        throw Error(where,
                    "impossible target: with the light moved to " + formatDir(newLight) +
                        " nothing blocks it at the target stroke (§3.2: no rotation of the map can move the "
                        "shadow there)");
    return moved;
}

}  // namespace envy
