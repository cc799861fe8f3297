#include "core/envmap/convert.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/envmap/map_projection.h"
#include "core/util/error.h"

namespace envy {

namespace {

/// Averages \p sample over an s×s grid of sub-cells of cube texel (f, i, j), each weighted
/// by its exact solid angle: a quadrature of the texel's mean radiance.
template <class Sampler>
Rgb averageOverTexel(int n, Face f, int i, int j, int s, const Sampler& sample) {
    if (s == 1) {
        const float a = (float(i) + 0.5f) * 2.0f / float(n) - 1.0f;
        const float b = (float(j) + 0.5f) * 2.0f / float(n) - 1.0f;
        return sample(directionOf(f, a, b));
    }
    const double cell = 2.0 / (double(n) * s);
    glm::dvec3 sum(0);
    double weight = 0;
    for (int v = 0; v < s; ++v)
        for (int u = 0; u < s; ++u) {
            const double a0 = -1 + (double(i) * s + u) * cell, b0 = -1 + (double(j) * s + v) * cell;
            const double w = faceRectSolidAngle(a0, b0, a0 + cell, b0 + cell);
            sum += glm::dvec3(sample(directionOf(f, float(a0 + cell / 2), float(b0 + cell / 2)))) * w;
            weight += w;
        }
    return Rgb(sum / weight);
}

template <class Sampler>
CubeMap fillCube(int n, int s, const Sampler& sample) {
    CubeMap out(n);
    tbb::parallel_for(0, kFaceCount * n, [&](int row) {
        const Face f = Face(row / n);
        const int j = row % n;
        for (int i = 0; i < n; ++i) out.at(f, i, j) = averageOverTexel(n, f, i, j, s, sample);
    });
    return out;
}

int powerOfTwoAtMost(int v) {
    int p = 1;
    while (p * 2 <= v) p *= 2;
    return p;
}

}  // namespace

CubeMap latLongToCube(const LatLongMap& src, int faceRes) {
    if (faceRes <= 0) faceRes = std::max(1, powerOfTwoAtMost(src.height() / 2));
    // Enough sub-samples that every source pixel under a texel is read: a cube texel
    // spans up to (π/2)/N radians, a lat-long pixel π/H.
    const int s = std::clamp(int(std::ceil(double(src.height()) / faceRes)), 1, 8);
    return fillCube(faceRes, s, [&](const Vec3& d) { return src.sampleBilinear(d); });
}

LatLongMap cubeToLatLong(const CubeMap& src, int height) {
    if (height <= 0) height = 2 * src.faceRes();
    const int width = 2 * height;
    LatLongMap out(width, height);
    const int s = std::clamp(int(std::ceil(2.0 * src.faceRes() / height)), 1, 8);
    tbb::parallel_for(0, height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            // Sub-rows weighted by their exact solid angle (∝ Δ sin latitude).
            glm::dvec3 sum(0);
            double weight = 0;
            for (int v = 0; v < s; ++v) {
                const double y0 = y + double(v) / s, y1 = y + double(v + 1) / s;
                const double w = std::sin(kPiD * (0.5 - y0 / height)) - std::sin(kPiD * (0.5 - y1 / height));
                for (int u = 0; u < s; ++u) {
                    const Vec3 d = out.direction(float(x + (u + 0.5) / s), float((y0 + y1) / 2));
                    sum += glm::dvec3(src.sampleBilinear(d)) * w;
                    weight += w;
                }
            }
            out.at(x, y) = Rgb(sum / weight);
        }
    });
    return out;
}

CubeMap downsample(const CubeMap& src, int target) {
    const int n = src.faceRes();
    if (target <= 0 || n % target != 0)
        throw Error("cannot box-filter a cube map of face resolution " + std::to_string(n) + " to " +
                    std::to_string(target) + " (it must divide it)");
    if (target == n) return src;
    const int f = n / target;
    const auto& omega = src.geometry().solidAngles;
    CubeMap out(target);
    tbb::parallel_for(0, kFaceCount * target, [&](int row) {
        const Face face = Face(row / target);
        const int j = row % target;
        for (int i = 0; i < target; ++i) {
            // Σ L·Ω / Σ Ω over the children: the parent's mean radiance, so ∫L dω is exact.
            glm::dvec3 sum(0);
            double weight = 0;
            for (int v = 0; v < f; ++v)
                for (int u = 0; u < f; ++u) {
                    const size_t k = src.index(face, i * f + u, j * f + v);
                    sum += glm::dvec3(src[k]) * double(omega[k]);
                    weight += omega[k];
                }
            out.at(face, i, j) = Rgb(sum / weight);
        }
    });
    return out;
}

CubeMap resample(const CubeMap& src, int target) {
    if (target == src.faceRes()) return src;
    if (target < src.faceRes() && src.faceRes() % target == 0) return downsample(src, target);
    const int s = std::clamp(int(std::ceil(double(src.faceRes()) / target)), 1, 8);
    return fillCube(target, s, [&](const Vec3& d) { return src.sampleBilinear(d); });
}

ImageRgb hemispheres(const CubeMap& src, int size) {
    ImageRgb out(2 * size, size);
    tbb::parallel_for(0, size, [&](int y) {
        for (int x = 0; x < 2 * size; ++x) {
            const bool top = x < size;
            const float u = (float(x % size) + 0.5f) / float(size) * 2 - 1;
            const float v = (float(y) + 0.5f) / float(size) * 2 - 1;
            if (u * u + v * v > 1) continue;
            const Vec3 d = hemisphereDirection(u, v, top);  // core/envmap/map_projection.h
            out.at(x, y) = src.sampleBilinear(d);
        }
    });
    return out;
}

}  // namespace envy
