#include "core/edit/warp.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/edit/cube_topology.h"
#include "core/util/error.h"

namespace envy {

namespace {

constexpr int kMaxSupersampling = 4;

/// m×m supersampling for a destination texel whose pre-image region is \p ratio times
/// smaller in solid angle than the texel (ratio ≤ 1: one sample).
int supersampling(double ratio) {
    if (ratio <= 1.0 + 1e-6) return 1;
    return std::min(kMaxSupersampling, int(std::ceil(std::sqrt(ratio) - 1e-6)));
}

/// Per-channel rescale of \p out so its integral over \p region matches \p target.
Rgb energyScale(const glm::dvec3& target, const glm::dvec3& now) {
    Rgb s(1);
    for (int c = 0; c < 3; ++c)
        if (now[c] != 0) s[c] = float(target[c] / now[c]);
    return s;
}

}  // namespace

CubeMap rotateMap(const CubeMap& map, const Mat3& r) {
    const int n = map.faceRes();
    const CubeTopology& topo = CubeTopology::of(n);
    const auto omega = topo.solidAngles();
    const auto dirs = topo.directions();
    const Mat3 inverse = glm::transpose(r);
    // Texels within two steps of the source's non-zero texels: a destination whose
    // pre-image lands elsewhere reads only zeros (its bilinear and supersampled reads stay
    // within that reach), so it is skipped. Foreground layers are mostly zero.
    // A dense map (a whole environment, not a foreground layer) is near everywhere: skip
    // the neighbour walk, which would cost 84 visits per texel for nothing.
    const size_t lit = size_t(std::count_if(map.texels().begin(), map.texels().end(), [](const Rgb& c) { return c != Rgb(0); }));
    std::vector<uint8_t> near(map.texelCount(), lit * 4 > map.texelCount() ? 1 : 0);
    for (uint32_t k = 0; k < map.texelCount() && lit * 4 <= map.texelCount(); ++k)
        if (map[k] != Rgb(0)) {
            near[k] = 1;
            for (uint32_t a : topo.neighbours(k)) {
                near[a] = 1;
                for (uint32_t b : topo.neighbours(a)) {
                    near[b] = 1;
                    for (uint32_t c : topo.neighbours(b)) near[c] = 1;
                }
            }
        }
    CubeMap out(n);
    auto read = [&](const Vec3& d) {
        const BilinearTaps t = topo.bilinear(d);
        return map[t.index[0]] * t.weight[0] + map[t.index[1]] * t.weight[1] + map[t.index[2]] * t.weight[2] +
               map[t.index[3]] * t.weight[3];
    };
    tbb::parallel_for(0, kFaceCount * n, [&](int row) {
        const Face f = Face(row / n);
        const int j = row % n;
        for (int i = 0; i < n; ++i) {
            const size_t k = map.index(f, i, j);
            const Vec3 pre = inverse * dirs[k];
            const uint32_t under = topo.texelOf(pre);
            if (!near[under]) continue;
            // A rotation keeps solid angles, so the pre-image of texel k has Ω_k; the
            // source texels there have Ω of the texel under `pre`.
            const int m = supersampling(double(omega[k]) / double(omega[under]));
            if (m == 1) {
                out[k] = read(pre);
                continue;
            }
            Rgb sum(0);
            for (int v = 0; v < m; ++v)
                for (int u = 0; u < m; ++u)
                    sum += read(inverse * topo.directionAt(f, float(i) + (float(u) + 0.5f) / float(m),
                                                           float(j) + (float(v) + 0.5f) / float(m)));
            out[k] = sum / float(m * m);
        }
    });
    out *= energyScale(glm::dvec3(map.integral()), glm::dvec3(out.integral()));
    return out;
}

CubeMap sharpenMap(const CubeMap& map, double s, std::optional<Vec3> centre) {
    if (!(s > 0) || !std::isfinite(s)) throw Error("sharpen", "the shrink ratio s must be positive");
    if (centre && !(glm::length(*centre) > 0))
        throw Error("sharpen", "the centre direction must be non-zero");
    const int n = map.faceRes();
    const CubeTopology& topo = CubeTopology::of(n);
    const CubeTiles& tiles = CubeTiles::of(n);
    const auto omega = topo.solidAngles();
    const auto dirs = topo.directions();
    std::vector<uint8_t> support(map.texelCount());
    for (size_t k = 0; k < map.texelCount(); ++k)
        support[k] = map[k].r != 0 || map[k].g != 0 || map[k].b != 0;
    const Components comps = connectedComponents(n, support);
    std::vector<std::vector<uint32_t>> members(size_t(comps.count));
    for (uint32_t k = 0; k < comps.label.size(); ++k)
        if (comps.label[k] >= 0) members[size_t(comps.label[k])].push_back(k);

    CubeMap out(n);
    const int m = supersampling(1.0 / (s * s));  // the lookup magnifies angles by 1/s
    std::vector<uint32_t> candidates, stamp(tiles.tileCount(), 0);
    for (int32_t c = 0; c < comps.count; ++c) {
        const auto& texels = members[size_t(c)];
        // §3.2: ω_c is the component's brightest direction unless given.
        uint32_t brightest = texels[0];
        glm::dvec3 energy(0);
        for (uint32_t k : texels) {
            if (luminance(map[k]) > luminance(map[brightest])) brightest = k;
            energy += glm::dvec3(map[k]) * double(omega[k]);
        }
        const Vec3 wc = centre ? glm::normalize(*centre) : dirs[brightest];
        float radius = 0;  // the component lies within `radius` of ω_c
        for (uint32_t k : texels) radius = std::max(radius, angleBetween(wc, dirs[k]) + topo.texelRadius(k));
        radius = std::min(radius, kPi);
        const float reach = std::min(kPi, float(s) * radius + 2.0f * topo.texelRadius(brightest));

        candidates.clear();
        tiles.tilesNear(Cone{wc, 0.0f}, reach, candidates, stamp, uint32_t(c) + 1);
        // Source value of this component alone at a direction (zero outside it).
        auto read = [&](const Vec3& d) {
            const BilinearTaps t = topo.bilinear(d);
            Rgb v(0);
            for (int q = 0; q < 4; ++q)
                if (comps.label[t.index[q]] == c) v += map[t.index[q]] * t.weight[q];
            return v;
        };
        auto lookup = [&](const Vec3& w) -> Rgb {
            const float theta = angleBetween(wc, w);
            const float phi = float(theta / s);
            if (phi > radius) return Rgb(0);
            if (theta == 0) return read(wc);
            // Rotate ω_c toward ω about ω_c × ω by φ: ω_c cos φ + e sin φ, e ⟂ ω_c in the plane.
            const Vec3 e = glm::normalize(w - glm::dot(w, wc) * wc);
            return read(wc * std::cos(phi) + e * std::sin(phi));
        };
        std::vector<Rgb> values(candidates.size() * size_t(tiles.tileSize()) * tiles.tileSize(), Rgb(0));
        tbb::parallel_for(size_t(0), candidates.size(), [&](size_t q) {
            const auto tileTexels = tiles.texels(candidates[q]);
            for (size_t e = 0; e < tileTexels.size(); ++e) {
                const uint32_t k = tileTexels[e];
                const Vec3 d = dirs[k];
                if (angleBetween(wc, d) > reach) continue;
                if (m == 1) {
                    values[q * tileTexels.size() + e] = lookup(d);
                    continue;
                }
                const Face f = Face(k / (size_t(n) * n));
                const int i = int(k % n), j = int((k / n) % n);
                Rgb sum(0);
                for (int v = 0; v < m; ++v)
                    for (int u = 0; u < m; ++u)
                        sum += lookup(topo.directionAt(f, float(i) + (float(u) + 0.5f) / float(m),
                                                       float(j) + (float(v) + 0.5f) / float(m)));
                values[q * tileTexels.size() + e] = sum / float(m * m);
            }
        });
        glm::dvec3 now(0);
        for (size_t q = 0; q < candidates.size(); ++q) {
            const auto tileTexels = tiles.texels(candidates[q]);
            for (size_t e = 0; e < tileTexels.size(); ++e)
                now += glm::dvec3(values[q * tileTexels.size() + e]) * double(omega[tileTexels[e]]);
        }
        if (!(now.x > 0 || now.y > 0 || now.z > 0)) {
            // Nothing was sampled (a sliver thinner than the samples): keep it as it was.
            for (uint32_t k : texels) out[k] += map[k];
            continue;
        }
        const Rgb scale = energyScale(energy, now);
        for (size_t q = 0; q < candidates.size(); ++q) {
            const auto tileTexels = tiles.texels(candidates[q]);
            for (size_t e = 0; e < tileTexels.size(); ++e)
                out[tileTexels[e]] += values[q * tileTexels.size() + e] * scale;
        }
    }
    return out;
}

}  // namespace envy
