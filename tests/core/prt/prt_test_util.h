#pragma once
// Test fixtures shared by the prt tests: a synthetic in-memory transport with smooth and
// sharp lobes and zeroed (shadowed) regions, procedural environment maps, and a
// double-precision brute-force render to compare against.
#include <cmath>
#include <memory>
#include <random>

#include "core/envmap/cubemap.h"
#include "core/image/image.h"
#include "core/transport/transport_source.h"

namespace envy::test {

inline Vec3 randomUnit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    Vec3 v(g(rng), g(rng), g(rng));
    return glm::normalize(v);
}

/// Every pixel: a diffuse cosine lobe around a random normal (smooth), a sharp glossy lobe
/// exp(s·(ω·r − 1)) (s up to 400) and a shadow cap of zeroed directions, times the texel
/// solid angle. RGB albedos differ per pixel so channels are not proportional.
inline std::unique_ptr<InMemoryTransport> lobeTransport(int w, int h, int n, uint32_t seed = 1,
                                                        uint64_t key = 7) {
    auto t = std::make_unique<InMemoryTransport>(w, h, n, key);
    const CubeGeometry& g = CubeGeometry::of(n);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u01(0, 1);
    for (uint32_t p = 0; p < t->pixelCount(); ++p) {
        const Vec3 nrm = randomUnit(rng), r = randomUnit(rng), cap = randomUnit(rng);
        const Rgb kd(0.2f + 0.6f * u01(rng), 0.2f + 0.6f * u01(rng), 0.2f + 0.6f * u01(rng));
        const Rgb ks =
            Rgb(0.1f + 0.4f * u01(rng)) * Rgb(1.0f, 0.8f + 0.2f * u01(rng), 0.6f + 0.4f * u01(rng));
        const float sharp = 20.0f + 380.0f * u01(rng);
        const float capCos = std::cos(0.3f + 0.6f * u01(rng));
        auto row = t->row(p);
        for (size_t j = 0; j < row.size(); ++j) {
            const Vec3& d = g.directions[j];
            const float c = glm::dot(nrm, d);
            if (c <= 0 || glm::dot(cap, d) > capCos) continue;  // below the horizon / shadowed
            const float lobe = std::exp(sharp * (glm::dot(r, d) - 1)) * sharp / (2 * kPi);
            row[j] = (kd / kPi + ks * lobe) * c * g.solidAngles[j];
        }
        PixelSample& s = t->pixelMut(p);
        s.hit = true;
        s.normal = nrm;
        s.coverage = 1;
    }
    return t;
}

/// A sky: blue-to-white gradient above, dim brown ground below, a small bright sun.
inline CubeMap skyMap(int n, Vec3 sunDir = Vec3(0.3f, 0.6f, 0.74f), float sun = 500.0f) {
    CubeMap m(n);
    sunDir = glm::normalize(sunDir);
    for (size_t k = 0; k < m.texelCount(); ++k) {
        const Vec3 d = m.direction(k);
        Rgb c =
            d.y > 0 ? glm::mix(Rgb(0.9f, 0.9f, 1.0f), Rgb(0.2f, 0.4f, 1.0f), d.y) : Rgb(0.25f, 0.18f, 0.1f);
        if (glm::dot(d, sunDir) > 0.995f) c += Rgb(sun, sun * 0.9f, sun * 0.7f);
        m[k] = c;
    }
    return m;
}

/// Independent reference: Σ_j T[p][j]·L_j in double.
inline std::vector<DVec3> bruteForce(const TransportSource& t, const CubeMap& light) {
    std::vector<DVec3> out(t.pixelCount(), DVec3(0));
    std::vector<Rgb> row(t.texelCount());
    for (uint32_t p = 0; p < t.pixelCount(); ++p) {
        t.readRow(p, row);
        for (size_t j = 0; j < row.size(); ++j) out[p] += DVec3(row[j]) * DVec3(light[j]);
    }
    return out;
}

inline double relError(const ImageRgb& img, const std::vector<DVec3>& ref) {
    double num = 0, den = 0;
    for (size_t p = 0; p < ref.size(); ++p)
        for (int c = 0; c < 3; ++c) {
            const double d = double(img.pixels[p][c]) - ref[p][c];
            num += d * d;
            den += ref[p][c] * ref[p][c];
        }
    return std::sqrt(num / den);
}

}  // namespace envy::test
