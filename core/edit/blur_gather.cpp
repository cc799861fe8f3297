#include "core/edit/blur_gather.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#if defined(__AVX512F__)
// GCC 12 warns about the self-initialised _mm512_undefined_*() inside its own intrinsics
// headers (GCC bug 105593); the warning is about the headers, not this code.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "core/edit/cube_topology.h"
#include "core/edit/simd.h"

namespace envy::blur_detail {

using namespace record;

float cutoffAngle(double kappa) {
    const double u = -std::log(kCutoff) / kappa;
    return u >= 2 ? kPi : float(std::acos(1.0 - u));
}

namespace {

using simd::fv;
constexpr int kW = simd::kWidth;
constexpr int kSlots = SourceSet::kSlots;

/// One table per resolution, built on first use and shared (a CubeGeometry-style cache).
template <class T>
const T& perResolution(int n) {
    static std::mutex mutex;
    static std::map<int, std::unique_ptr<T>> tables;
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = tables[n];
    if (!slot) slot = std::make_unique<T>(n);
    return *slot;
}

/// The texel records of one resolution without their κ and light: the texels in cluster
/// order (2×2 quads of each 4×4 tile), b = ω − c (c the tile's axis), and the bounds.
/// Only κ and the light change from one blur to the next.
struct TexelLayout {
    SourceSet shape;  ///< bounds and record offsets
    std::vector<uint32_t> texel;
    std::vector<Vec3> b;
    int perTile = 0;

    explicit TexelLayout(int n) {
        const CubeTiles& tiles = CubeTiles::of(n);
        const CubeGeometry& g = CubeGeometry::of(n);
        const int t = tiles.tileSize(), size = t == 1 ? 1 : 4, clusters = t * t / size;
        perTile = t * t;
        shape = emptySet(n, 1.0);
        for (uint32_t tile = 0; tile < tiles.tileCount(); ++tile) {
            const Vec3 axis = tiles.cone(tile).axis;
            uint32_t* first = &shape.ownFirstRecord[size_t(tile) * (kSlots + 1)];
            for (int q = 0; q <= kSlots; ++q)
                first[q] = uint32_t(texel.size()) + uint32_t(std::min(q, clusters) * size);
            for (int q = 0; q < clusters; ++q) {
                Vec3 points[4];
                for (int i = 0; i < size; ++i) {
                    // Quad q of a 4×4 tile at (q % 2, q / 2), its texels row by row.
                    const int u = t == 4 ? (q % 2) * 2 + i % 2 : i % t,
                              v = t == 4 ? (q / 2) * 2 + i / 2 : i / t;
                    const uint32_t k = tiles.texels(tile)[size_t(v) * t + u];
                    texel.push_back(k);
                    b.push_back(g.directions[k] - axis);
                    points[i] = g.directions[k];
                }
                bound(std::span<const Vec3>(points, size_t(size)),
                      &shape.ownBounds[size_t(tile) * 4 * kSlots], q);
            }
        }
        boundTiles(shape);
    }
};

/// The destination tiles of one resolution as the gather reads them: each tile's texel
/// directions across kSlots lanes (the last repeated) and its chord radius about its axis.
struct DestLayout {
    std::vector<float> x, y, z, radius;

    explicit DestLayout(int n) {
        const CubeTiles& tiles = CubeTiles::of(n);
        const CubeGeometry& g = CubeGeometry::of(n);
        for (uint32_t t = 0; t < tiles.tileCount(); ++t) {
            const auto dest = tiles.texels(t);
            const Vec3 axis = tiles.cone(t).axis;
            float r2 = 0;
            for (int q = 0; q < kSlots; ++q) {
                const Vec3 d = g.directions[dest[std::min(size_t(q), dest.size() - 1)]];
                x.push_back(d.x), y.push_back(d.y), z.push_back(d.z);
                r2 = std::max(r2, glm::dot(d - axis, d - axis));
            }
            radius.push_back(std::sqrt(r2) * 1.0001f + 1e-7f);
        }
    }
};

/// 2^t for any t that matters here (results below 2⁻¹²⁴ may read as 0 or about 2⁻¹²⁴:
/// callers only sum them), relative error below 3·10⁻⁶: 2^f for f = t − round(t) ∈ [−½, ½]
/// is the degree-4 minimax polynomial of simd::exp2NonPositive; AVX-512 rounds and scales
/// by 2^n in one instruction each (vrndscaleps, vscalefps): seven operations in all.
inline fv exp2Any(fv t) {
#if defined(__AVX512F__)
    const __m512 n = _mm512_roundscale_ps((__m512)t, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    const fv f = t - (fv)n;
    fv p = simd::splat(0.009570101908f);
    p = p * f + simd::splat(0.05591786032f);
    p = p * f + simd::splat(0.2402474483f);
    p = p * f + simd::splat(0.6931218147f);
    p = p * f + simd::splat(0.9999992614f);
    return (fv)_mm512_scalef_ps((__m512)p, n);
#else
    return simd::exp2NonPositive(t);
#endif
}

/// Sums of w·Ω and w·Ω·L for G vectors of destinations.
template <int G>
struct Sums {
    fv w[G], r[G], g[G], b[G];
    Sums() {
        for (int i = 0; i < G; ++i) w[i] = r[i] = g[i] = b[i] = simd::splat(0);
    }
};

/// Destinations relative to a source tile's axis: a = ω − c and |a|².
template <int G>
struct Lanes {
    fv x[G], y[G], z[G], aa[G];
};

/// Adds record \p p to \p sums: the inner loop (texels: 15 vector operations).
template <int G, bool Boxes>
[[gnu::always_inline]] inline void addRecord(const float* p, const Lanes<G>& a, Sums<G>& sums) {
#pragma GCC unroll 2
    for (int g = 0; g < G; ++g) {
        fv e;
        if constexpr (Boxes) {
            fv t = a.aa[g] + p[kBeta];
            t = a.x[g] * p[kGx] + t;
            t = a.y[g] * p[kGy] + t;
            t = a.z[g] * p[kGz] + t;
            e = t * p[kS2] + p[kS];
            e = t * e + p[kC0];
        } else {
            e = a.aa[g] * p[kS] + p[kBeta];
            e = a.x[g] * p[kGx] + e;
            e = a.y[g] * p[kGy] + e;
            e = a.z[g] * p[kGz] + e;
        }
        const fv w = exp2Any(e);
        sums.w[g] += w * p[kOmega];
        sums.r[g] += w * p[kR];
        sums.g[g] += w * p[kG];
        sums.b[g] += w * p[kB];
    }
}

/// The slots of a tile whose cluster lies within \p reach (plus its own radius) of \p c,
/// into \p kept; returns their count.
inline int slotsWithin(const float* bounds, const Vec3& c, float reach, uint8_t* kept) {
#if defined(__AVX512F__)
    const fv ex = simd::load(bounds) - c.x, ey = simd::load(bounds + kSlots) - c.y,
             ez = simd::load(bounds + 2 * kSlots) - c.z, r = simd::load(bounds + 3 * kSlots) + reach;
    const fv d = ex * ex + ey * ey + ez * ez - r * r;
    const __mmask16 m = _mm512_cmp_ps_mask((__m512)d, _mm512_setzero_ps(), _CMP_LE_OQ);
    const __m128i ids = _mm512_cvtepi32_epi8(_mm512_maskz_compress_epi32(
        m, _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(kept), ids);
    return __builtin_popcount(m);
#else
    int n = 0;
    for (int q = 0; q < kSlots; ++q) {
        const float ex = bounds[q] - c.x, ey = bounds[kSlots + q] - c.y, ez = bounds[2 * kSlots + q] - c.z,
                    r = reach + bounds[3 * kSlots + q];
        kept[n] = uint8_t(q);
        n += ex * ex + ey * ey + ez * ez <= r * r;
    }
    return n;
#endif
}

struct Scratch {
    std::vector<uint32_t> tiles, stamp, list;
    uint32_t generation = 0;
};

/// One destination tile (texels \p dest, axis \p axis, its lanes in \p layout at \p t)
/// against the source tiles \p candidates.
template <int G, bool Quads, bool Boxes>
void gatherTile(const SourceSet& src, const CubeTiles& srcTiles, Scratch& s, const DestLayout& layout,
                uint32_t t, std::span<const uint32_t> dest, const Vec3& axis, float chordCut,
                const CubeGeometry& dg, CubeMap& out) {
    fv dx[G], dy[G], dz[G];
    for (int g = 0; g < G; ++g) {
        dx[g] = simd::load(&layout.x[size_t(t) * kSlots + g * kW]);
        dy[g] = simd::load(&layout.y[size_t(t) * kSlots + g * kW]);
        dz[g] = simd::load(&layout.z[size_t(t) * kSlots + g * kW]);
    }
    // A cluster farther than chord(cut) + max|ω − c| + its radius from the tile's axis c
    // weighs < cutoff for every destination ω of the tile (triangle inequality for chords).
    const float reach = chordCut + layout.radius[t];
    // Two sets of sums, alternating records, so consecutive records do not wait on each
    // other's additions.
    Sums<G> even, odd;
    const float* rec = src.records.get();
    alignas(16) uint8_t kept[kSlots + 16];
    uint32_t* list = s.list.data();
    for (uint32_t tile : s.tiles) {
        // The flood ran for a block of destination tiles: first the source tile as a whole.
        const Vec3 c = srcTiles.cone(tile).axis;
        const float r = reach + src.tileRadius[tile];
        if (glm::dot(c - axis, c - axis) > r * r) continue;
        const int n = slotsWithin(&src.bounds[size_t(tile) * 4 * kSlots], axis, reach, kept);
        if (n == 0) continue;
        Lanes<G> a;
        for (int g = 0; g < G; ++g) {
            a.x[g] = dx[g] - c.x, a.y[g] = dy[g] - c.y, a.z[g] = dz[g] - c.z;
            a.aa[g] = a.x[g] * a.x[g] + a.y[g] * a.y[g] + a.z[g] * a.z[g];
        }
        const uint32_t* first = &src.firstRecord[size_t(tile) * (kSlots + 1)];
        if constexpr (Quads) {
            for (int q = 0; q < n; ++q) {
                const float* p = rec + size_t(first[kept[q]]) * kRecordFloats;
                addRecord<G, Boxes>(p, a, even);
                addRecord<G, Boxes>(p + kRecordFloats, a, odd);
                addRecord<G, Boxes>(p + 2 * kRecordFloats, a, even);
                addRecord<G, Boxes>(p + 3 * kRecordFloats, a, odd);
            }
        } else {
            // Clusters of varying size (mostly one record): their records listed first, so
            // the arithmetic runs over one list, two records at a time.
            uint32_t m = 0;
            for (int q = 0; q < n; ++q)
                for (uint32_t j = first[kept[q]]; j < first[kept[q] + 1]; ++j) list[m++] = j;
            uint32_t q = 0;
            for (; q + 1 < m; q += 2) {
                addRecord<G, Boxes>(rec + size_t(list[q]) * kRecordFloats, a, even);
                addRecord<G, Boxes>(rec + size_t(list[q + 1]) * kRecordFloats, a, odd);
            }
            if (q < m) addRecord<G, Boxes>(rec + size_t(list[q]) * kRecordFloats, a, even);
        }
    }
    for (size_t q = 0; q < dest.size(); ++q) {
        const int g = int(q / kW), l = int(q % kW);
        const uint32_t k = dest[q];
        const float sw = even.w[g][l] + odd.w[g][l];
        const Rgb num(even.r[g][l] + odd.r[g][l], even.g[g][l] + odd.g[g][l], even.b[g][l] + odd.b[g][l]);
        // Only a kernel far narrower than the source texels can miss every record.
        out[k] = sw > 0 ? num / sw : src.nearest->sampleNearest(dg.directions[k]);
    }
}

}  // namespace

namespace record {

SourceSet emptySet(int level, double kappa) {
    const size_t tiles = CubeTiles::of(level).tileCount();
    SourceSet s;
    s.level = level;
    s.kappa = kappa;
    s.ownBounds.assign(tiles * 4 * kSlots, 0.0f);
    for (size_t t = 0; t < tiles; ++t)
        for (int c = 0; c < 3; ++c) std::fill_n(&s.ownBounds[(t * 4 + c) * kSlots], kSlots, kNowhere);
    s.ownFirstRecord.assign(tiles * (kSlots + 1), 0);
    s.bounds = s.ownBounds;
    s.firstRecord = s.ownFirstRecord;
    s.tileIsDark.assign(tiles, 1);
    return s;
}

void bound(std::span<const Vec3> points, float* bounds, int slot) {
    Vec3 centre(0);
    for (const Vec3& p : points) centre += p;
    centre /= float(std::max<size_t>(1, points.size()));
    float radius = 0;
    for (const Vec3& p : points) radius = std::max(radius, glm::length(p - centre));
    bounds[slot] = centre.x, bounds[kSlots + slot] = centre.y, bounds[2 * kSlots + slot] = centre.z;
    bounds[3 * kSlots + slot] = radius * 1.0001f + 1e-7f;
}

void boundTiles(SourceSet& s) {
    const CubeTiles& tiles = CubeTiles::of(s.level);
    s.ownTileRadius.assign(tiles.tileCount(), 0.0f);
    for (uint32_t t = 0; t < tiles.tileCount(); ++t) {
        const Vec3 axis = tiles.cone(t).axis;
        const float* b = &s.ownBounds[size_t(t) * 4 * kSlots];
        float r = 0;
        for (int q = 0; q < kSlots; ++q)
            if (b[q] != kNowhere)
                r = std::max(
                    r, glm::length(Vec3(b[q], b[kSlots + q], b[2 * kSlots + q]) - axis) + b[3 * kSlots + q]);
        s.ownTileRadius[t] = r * 1.0001f + 1e-7f;
    }
    s.tileRadius = s.ownTileRadius;
}

}  // namespace record

SourceSet texelSources(const CubeMap& map, double kappa) {
    const int n = map.faceRes();
    const TexelLayout& layout = perResolution<TexelLayout>(n);
    const CubeTiles& tiles = CubeTiles::of(n);
    const CubeGeometry& g = map.geometry();
    SourceSet s;
    s.level = n;
    s.kappa = kappa;
    s.bounds = layout.shape.bounds;
    s.firstRecord = layout.shape.firstRecord;
    s.tileRadius = layout.shape.tileRadius;
    s.quads = tiles.tileSize() > 1;  // 2×2 clusters of 4×4 tiles, or one of a 2×2 tile
    s.tileIsDark.resize(tiles.tileCount());
    s.records.reset(new float[layout.texel.size() * kRecordFloats]);
    const float sc = float(-0.5 * kappa * kLog2e);
    const size_t per = size_t(layout.perTile);
    tbb::parallel_for(uint32_t(0), uint32_t(tiles.tileCount()), [&](uint32_t t) {
        bool dark = true;
        for (size_t i = t * per; i < (t + 1) * per; ++i) {
            const uint32_t k = layout.texel[i];
            const Vec3& b = layout.b[i];
            const float o = g.solidAngles[k];
            dark = dark && map[k] == Rgb(0);
            float* f = &s.records[i * kRecordFloats];
            f[kBeta] = sc * glm::dot(b, b);
            f[kGx] = -2 * sc * b.x, f[kGy] = -2 * sc * b.y, f[kGz] = -2 * sc * b.z;
            f[kS] = sc;
            f[kOmega] = o;
            f[kR] = map[k].r * o, f[kG] = map[k].g * o, f[kB] = map[k].b * o;
        }
        s.tileIsDark[t] = dark;
    });
    s.nearest = &map;
    return s;
}

CubeMap gather(const SourceSet& src, int destRes, ProgressFn progress) {
    const CubeTiles& srcTiles = CubeTiles::of(src.level);
    // Every destination of a tile is weighed against every cluster within reach of the
    // tile, so destination tiles are as small as the vector width allows: 4×4.
    const CubeTiles& dstTiles = CubeTiles::of(destRes);
    const CubeGeometry& dg = CubeGeometry::of(destRes);
    const DestLayout& layout = perResolution<DestLayout>(destRes);
    // Widened sources reach further: cut at the widest kernel (a box's exponent falls off
    // at (1 − V)κ_j at least, see writeBox in blur_boxes.cpp).
    const double v = src.widestVariance;
    const float cut = cutoffAngle((1 - v) / (1.0 / src.kappa + v));
    const float chordCut = cut >= kPi ? 2.0f : 2.0f * std::sin(0.5f * cut);
    // The flood that finds the source tiles near a destination runs once per block of
    // 2×2 destination tiles (a tile of the half resolution) where the resolution allows.
    const bool blocked = destRes % 8 == 0 && dstTiles.tileSize() == 4;
    const CubeTiles& blocks = blocked ? CubeTiles::of(destRes / 2) : dstTiles;
    const uint32_t tileRes = uint32_t(dstTiles.tileRes()), blockRes = uint32_t(blocks.tileRes());
    uint32_t listSize = 1;
    for (size_t t = 0; t < srcTiles.tileCount(); ++t)
        listSize = std::max(listSize,
                            src.firstRecord[t * (kSlots + 1) + kSlots] - src.firstRecord[t * (kSlots + 1)]);
    tbb::enumerable_thread_specific<Scratch> scratch([&] {
        Scratch s;
        s.stamp.assign(srcTiles.tileCount(), 0);
        s.list.resize(listSize);
        return s;
    });
    CubeMap out(destRes);
    ProgressTracker tracker(std::move(progress), blocks.tileCount());
    tbb::parallel_for(uint32_t(0), uint32_t(blocks.tileCount()), [&](uint32_t b) {
        if (tracker.cancelled()) return;
        uint32_t tilesOf[4] = {b, b, b, b};
        int count = 1;
        if (blocked) {
            const uint32_t face = b / (blockRes * blockRes), bj = b / blockRes % blockRes, bi = b % blockRes;
            count = 0;
            for (uint32_t dj = 0; dj < 2; ++dj)
                for (uint32_t di = 0; di < 2; ++di)
                    tilesOf[count++] = (face * tileRes + 2 * bj + dj) * tileRes + 2 * bi + di;
        }
        Scratch& s = scratch.local();
        s.tiles.clear();
        srcTiles.tilesNear(blocks.cone(b), cut, s.tiles, s.stamp, ++s.generation);
        // Dark source tiles add nothing to the numerator: a sparse foreground (a sun)
        // costs only where it has light; where every candidate is dark the result is 0.
        const bool dark =
            std::all_of(s.tiles.begin(), s.tiles.end(), [&](uint32_t c) { return src.tileIsDark[c] != 0; });
        for (int q = 0; q < count; ++q) {
            const uint32_t t = tilesOf[q];
            const auto dest = dstTiles.texels(t);
            if (dark) {
                for (uint32_t k : dest) out[k] = Rgb(0);
                continue;
            }
            const Vec3& axis = dstTiles.cone(t).axis;
            auto run = [&]<int G>() {
                if (src.boxes)
                    gatherTile<G, false, true>(src, srcTiles, s, layout, t, dest, axis, chordCut, dg, out);
                else if (src.quads)
                    gatherTile<G, true, false>(src, srcTiles, s, layout, t, dest, axis, chordCut, dg, out);
                else
                    gatherTile<G, false, false>(src, srcTiles, s, layout, t, dest, axis, chordCut, dg, out);
            };
            // The tile's texels across the vector lanes: one 16-wide or two 8-wide vectors.
            if (dest.size() > size_t(kW))
                run.template operator()<2>();
            else
                run.template operator()<1>();
        }
        tracker.advance();
    });
    tracker.throwIfCancelled();
    return out;
}

}  // namespace envy::blur_detail
