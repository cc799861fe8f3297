#include "core/edit/blur.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/edit/cube_topology.h"
#include "core/edit/simd.h"
#include "core/envmap/convert.h"
#include "core/util/error.h"

namespace envy {

namespace {

/// Weights below this are truncated (§3.2 blur; the lead's note).
constexpr double kCutoff = 1e-4;
/// Interpolating kernel of the coarse-to-fine step, in coarse texels: σ/√2 within these
/// bounds (0.6 already reconstructs the coarse samples to ~10⁻³; wider only costs time).
constexpr double kMinInterpolationSigma = 0.5;
constexpr double kMaxInterpolationSigma = 0.6;

/// Angle beyond which e^{κ(cos θ − 1)} < kCutoff.
float cutoffAngle(double kappa) {
    const double u = -std::log(kCutoff) / kappa;
    return u >= 2 ? kPi : float(std::acos(1.0 - u));
}

/// E[cos] of the normalised discrete kernel: Σ_i w_i Ω_i (ω_i·s) / Σ_i w_i Ω_i over the
/// texels i of resolution \p res, w_i = e^{κ(ω_i·s − 1)}. This is the first Legendre
/// moment a gather at that resolution really applies to a point at \p s.
double discreteMeanCosine(int res, const Vec3& s, double kappa) {
    const CubeTiles& tiles = CubeTiles::of(res);
    const CubeGeometry& g = CubeGeometry::of(res);
    std::vector<uint32_t> near, stamp(tiles.tileCount(), 0);
    tiles.tilesNear(Cone{s, 0.0f}, cutoffAngle(kappa), near, stamp, 1);
    double num = 0, den = 0;
    for (uint32_t t : near)
        for (uint32_t k : tiles.texels(t)) {
            const double c = glm::dot(glm::dvec3(g.directions[k]), glm::dvec3(s));
            const double w = std::exp(kappa * (c - 1)) * g.solidAngles[k];
            num += w * c;
            den += w;
        }
    return num / den;
}

/// κ for which the gather to destinations at \p dest has mean cosine \p target for a
/// point source. Sources sit anywhere inside a destination texel (at their centroids),
/// so the moment is averaged over the four quarter-points of the texel at the +Z face
/// centre (the largest texels, where a discrete kernel is least resolved). Bisection in
/// log κ around the continuous solution.
double coarseSharpnessFor(int dest, double target) {
    const CubeTopology& topo = CubeTopology::of(dest);
    const uint32_t d = topo.texelOf(Vec3(0, 0, 1));
    const int i = int(d % dest), j = int((d / dest) % dest);
    std::vector<Vec3> positions;
    for (float v : {0.25f, 0.75f})
        for (float u : {0.25f, 0.75f})
            positions.push_back(topo.directionAt(Face::PosZ, float(i) + u, float(j) + v));
    auto moment = [&](double kappa) {
        double sum = 0;
        for (const Vec3& p : positions) sum += discreteMeanCosine(dest, p, kappa);
        return sum / double(positions.size());
    };
    const double guess = sharpnessForMeanCosine(target);
    double lo = std::log(guess / 8), hi = std::log(guess * 8);
    while (lo > std::log(1e-6) && moment(std::exp(lo)) > target) lo -= std::log(8.0);
    while (hi < std::log(1e9) && moment(std::exp(hi)) < target) hi += std::log(8.0);
    for (int i = 0; i < 24; ++i) {  // 8³ → 2⁻¹⁵ relative in κ
        const double mid = 0.5 * (lo + hi);
        (moment(std::exp(mid)) < target ? lo : hi) = mid;
    }
    return std::exp(0.5 * (lo + hi));
}

/// The texel nearest the +Z face centre: the largest texels, where a discrete kernel is
/// least resolved, stand for the whole map in the moment matching.
Vec3 faceCentreTexel(int res) {
    return CubeGeometry::of(res).directions[CubeTopology::of(res).texelOf(Vec3(0, 0, 1))];
}

}  // namespace

double meanCosine(double k) {
    if (k < 1e-3) return k / 3.0 - k * k * k / 45.0;
    if (k > 20) return 1.0 - 1.0 / k;  // coth k = 1 to double precision
    return 1.0 / std::tanh(k) - 1.0 / k;
}

double sharpnessForMeanCosine(double a) {
    if (!(a > 0 && a < 1)) throw Error("blur", "mean cosine must be in (0, 1)");
    // meanCosine is increasing: bisect in log k.
    double lo = std::log(1e-9), hi = std::log(1e12);
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (meanCosine(std::exp(mid)) < a ? lo : hi) = mid;
    }
    return std::exp(0.5 * (lo + hi));
}

namespace {

/// One source texel as the gather reads it: direction, a·Ω, a·L·Ω and its exponent scale
/// −κ_j·log₂e/2 (κ_j, a the source's own kernel: see gatherImpl), 32 bytes.
struct PackedTexel {
    float x, y, z, omega, r, g, b, scale;
};

/// \p src's texels tile by tile (CubeTiles order), so the gather streams each source
/// tile from one contiguous block instead of four scattered rows.
std::vector<PackedTexel> packTiles(const CubeMap& src, std::span<const Vec3> directions,
                                   std::span<const float> spread, double kappa,
                                   std::vector<uint8_t>& tileIsZero) {
    const CubeTiles& tiles = CubeTiles::of(src.faceRes());
    const CubeGeometry& g = src.geometry();
    std::vector<PackedTexel> buffer(src.texelCount());
    tileIsZero.assign(tiles.tileCount(), 1);
    size_t i = 0;
    for (uint32_t t = 0; t < tiles.tileCount(); ++t)
        for (uint32_t k : tiles.texels(t)) {
            if (src[k] != Rgb(0)) tileIsZero[t] = 0;
            // A source with its own spread V (per-axis variance, rad²) contributes the
            // normalised kernel widened to 1/κ + V: exponent κ_j = 1/(1/κ + V), amplitude
            // a = κ_j/κ (the 2D gaussians' normalisations).
            const double kj = spread.empty() ? kappa : 1.0 / (1.0 / kappa + double(spread[k]));
            const float w = g.solidAngles[k] * float(kj / kappa);
            const Vec3& d = directions.empty() ? g.directions[k] : directions[k];
            buffer[i++] =
                PackedTexel{d.x,          d.y,          d.z,          w,
                            src[k].r * w, src[k].g * w, src[k].b * w, float(-0.5 * kj * 1.44269504088896341)};
        }
    return buffer;
}

/// A map box-filtered to a coarser level, with each coarse texel's energy centroid and
/// spread about it (luminance-weighted; the centre and a uniform texel's spread where it
/// is black): gathering from the centroids keeps a feature's position exact, and widening
/// each source's kernel by its spread keeps its width exact, whether the texel holds a
/// point (a sun: no spread) or fills it.
struct CoarseSources {
    CubeMap map;
    std::vector<Vec3> centroids;
    std::vector<float> spread;  ///< per-axis variance about the centroid, rad²
};

CoarseSources downsampleWithCentroids(const CubeMap& fine, int coarse) {
    CoarseSources out{downsample(fine, coarse), {}, {}};
    const CubeGeometry& g = fine.geometry();
    const CubeGeometry& cg = out.map.geometry();
    const int n = fine.faceRes(), f = n / coarse;
    out.centroids.assign(out.map.texelCount(), Vec3(0));
    out.spread.assign(out.map.texelCount(), 0.0f);
    tbb::parallel_for(0, kFaceCount * coarse, [&](int row) {
        const int face = row / coarse, j = row % coarse;
        for (int i = 0; i < coarse; ++i) {
            DVec3 sum(0);
            double weight = 0, omega = 0;
            DVec3 uniform(0);
            for (int v = 0; v < f; ++v)
                for (int u = 0; u < f; ++u) {
                    const size_t k = (size_t(face) * n + size_t(j * f + v)) * n + size_t(i * f + u);
                    const double e = double(luminance(fine[k])) * g.solidAngles[k];
                    sum += DVec3(g.directions[k]) * e;
                    weight += e;
                    uniform += DVec3(g.directions[k]) * double(g.solidAngles[k]);
                    omega += g.solidAngles[k];
                }
            const size_t c = (size_t(face) * coarse + size_t(j)) * coarse + size_t(i);
            // For unit vectors E|ω − μ|² = 1 − |E ω|² (μ the normalised mean): the 2D
            // angular variance, half of it per axis.
            const bool lit = weight > 0 && glm::length(sum) > 0;
            const DVec3 mean = lit ? sum / weight : uniform / omega;
            out.centroids[c] = lit ? Vec3(glm::normalize(mean)) : cg.directions[c];
            out.spread[c] = float(std::max(0.0, 0.5 * (1.0 - glm::dot(mean, mean))));
        }
    });
    return out;
}

CubeMap gatherImpl(const CubeMap& src, std::span<const Vec3> directions, std::span<const float> spread,
                   int destRes, double kappa, ProgressFn progress);

}  // namespace

CubeMap gaussianGather(const CubeMap& src, int destRes, double kappa, ProgressFn progress) {
    return gatherImpl(src, {}, {}, destRes, kappa, std::move(progress));
}

namespace {

/// Σ w Ω L / Σ w Ω for up to G·kWidth destinations (\p dest, padded by repeating the last)
/// over the sources in \p spans: the inner loop of the gather.
template <int G>
void gatherGroups(std::span<const uint32_t> dest,
                  std::span<const std::pair<const PackedTexel*, size_t>> spans, const CubeGeometry& dg,
                  const CubeMap& src, CubeMap& out) {
    simd::fv dx[G], dy[G], dz[G], sw[G], sr[G], sg[G], sb[G];
#pragma GCC unroll 2
    for (int g = 0; g < G; ++g) {
        for (int l = 0; l < simd::kWidth; ++l) {
            const Vec3& d = dg.directions[dest[std::min(size_t(g * simd::kWidth + l), dest.size() - 1)]];
            dx[g][l] = d.x;
            dy[g][l] = d.y;
            dz[g][l] = d.z;
        }
        sw[g] = sr[g] = sg[g] = sb[g] = simd::splat(0);
    }
    // Fully unrolled so the G accumulator sets stay in registers.
    for (const auto& [first, count] : spans) {
        for (const PackedTexel& p : std::span<const PackedTexel>(first, count)) {
#pragma GCC unroll 2
            for (int g = 0; g < G; ++g) {
                const simd::fv ex = dx[g] - p.x, ey = dy[g] - p.y, ez = dz[g] - p.z;
                // κ(ω·ω' − 1) = −κ|ω − ω'|²/2, free of cancellation for small angles, and
                // e^{−κu/2} = 2^{−κu·log₂e/2}: p.scale folds both constants.
                const simd::fv w = simd::exp2NonPositive(p.scale * (ex * ex + ey * ey + ez * ez));
                sw[g] += w * p.omega;
                sr[g] += w * p.r;
                sg[g] += w * p.g;
                sb[g] += w * p.b;
            }
        }
    }
    for (size_t q = 0; q < dest.size(); ++q) {
        const int g = int(q / simd::kWidth), l = int(q % simd::kWidth);
        const uint32_t k = dest[q];
        // Only a kernel far narrower than the source texels can miss every centre.
        out[k] =
            sw[g][l] > 0 ? Rgb(sr[g][l], sg[g][l], sb[g][l]) / sw[g][l] : src.sampleNearest(dg.directions[k]);
    }
}

/// gaussianGather() with the sources at \p directions (one per texel of src) instead of
/// the texel centres, and each source's kernel widened by its own \p spread, when given.
CubeMap gatherImpl(const CubeMap& src, std::span<const Vec3> directions, std::span<const float> spread,
                   int destRes, double kappa, ProgressFn progress) {
    if (!(kappa > 0) || !std::isfinite(kappa)) throw Error("blur", "the kernel sharpness k must be positive");
    const CubeTiles& srcTiles = CubeTiles::of(src.faceRes());
    // Every destination of a tile is weighed against every source within cut + r_tile
    // of the tile, so tiles are as small as the vector width allows: 4×4.
    const CubeTiles& dstTiles = CubeTiles::of(destRes);
    const CubeGeometry& dg = CubeGeometry::of(destRes);
    std::vector<uint8_t> tileIsZero;
    const std::vector<PackedTexel> packed = packTiles(src, directions, spread, kappa, tileIsZero);
    const size_t perTile = size_t(srcTiles.tileSize()) * srcTiles.tileSize();
    // Widened sources reach further: cut at the widest kernel.
    float widest = 0;
    for (float v : spread) widest = std::max(widest, v);
    const float cut = cutoffAngle(1.0 / (1.0 / kappa + double(widest)));

    CubeMap out(destRes);
    struct Scratch {
        std::vector<uint32_t> tiles, stamp;
        std::vector<PackedTexel> kept;
        std::vector<std::pair<const PackedTexel*, size_t>> spans;
        uint32_t generation = 0;
    };
    tbb::enumerable_thread_specific<Scratch> scratch([&] {
        Scratch s;
        s.stamp.assign(srcTiles.tileCount(), 0);
        return s;
    });
    ProgressTracker tracker(std::move(progress), dstTiles.tileCount());
    tbb::parallel_for(uint32_t(0), uint32_t(dstTiles.tileCount()), [&](uint32_t t) {
        if (tracker.cancelled()) return;
        Scratch& s = scratch.local();
        s.tiles.clear();
        srcTiles.tilesNear(dstTiles.cone(t), cut, s.tiles, s.stamp, ++s.generation);
        // Black source tiles add nothing to the sums: a sparse foreground (a sun) costs
        // only where it has light. The kernel's normalisation Σ wΩ needs every tile,
        // though, so they are only dropped when every candidate is black.
        const bool anyLight =
            std::any_of(s.tiles.begin(), s.tiles.end(), [&](uint32_t c) { return !tileIsZero[c]; });
        const auto dest = dstTiles.texels(t);
        if (!anyLight) {
            for (uint32_t k : dest) out[k] = Rgb(0);
            tracker.advance();
            return;
        }
        // Sources beyond cut + r_d of the destination tile's axis weigh < cutoff for
        // every destination in it. Source tiles wholly within that reach are read in
        // place; the kept sources of tiles across its edge are copied into one list
        // (branch-free: every source is written, the count only advances for kept ones),
        // so the arithmetic below runs without data-dependent branches.
        const Cone& dc = dstTiles.cone(t);
        const float reach = cut + dc.radius;
        const float cosReach = reach >= kPi ? -2.0f : std::cos(reach);
        const float sinReach = reach >= kPi ? 0.0f : std::sin(reach);
        s.kept.resize(s.tiles.size() * perTile);
        s.spans.clear();
        size_t kept = 0;
        for (uint32_t tile : s.tiles) {
            const PackedTexel* p = &packed[size_t(tile) * perTile];
            // Wholly inside when ∠(axes) ≤ reach − r_s: cos(reach − r_s) by the sum rule.
            const float inner = reach - srcTiles.cone(tile).radius;
            const float cosInner = cosReach * srcTiles.cosRadius(tile) + sinReach * srcTiles.sinRadius(tile);
            if (reach >= kPi || (inner > 0 && glm::dot(dc.axis, srcTiles.cone(tile).axis) >= cosInner)) {
                s.spans.emplace_back(p, perTile);
                continue;
            }
            for (size_t j = 0; j < perTile; ++j, ++p) {
                s.kept[kept] = *p;
                kept += p->x * dc.axis.x + p->y * dc.axis.y + p->z * dc.axis.z >= cosReach;
            }
        }
        if (kept > 0) s.spans.emplace_back(s.kept.data(), kept);
        // The tile's texels across the vector lanes (one 16-wide or two 8-wide vectors),
        // the kept sources one at a time.
        if (dest.size() > size_t(simd::kWidth))
            gatherGroups<2>(dest, s.spans, dg, src, out);
        else
            gatherGroups<1>(dest, s.spans, dg, src, out);
        tracker.advance();
    });
    tracker.throwIfCancelled();
    return out;
}

}  // namespace

CubeMap blurMap(const CubeMap& map, double k, ProgressFn progress, const BlurSettings& settings) {
    if (!(k > 0) || !std::isfinite(k))
        throw Error("blur", "the kernel sharpness k must be positive (size 1/k)");
    const int n = map.faceRes();
    const double sigma = 1.0 / std::sqrt(k);
    // Halving levels of the map (while they divide, down to minLevel), texel size 2/R.
    auto coarsest = [&](double ratio) {
        int r = n;
        while (r % 2 == 0 && r / 2 >= settings.minLevel && sigma >= ratio * 2.0 / (r / 2)) r /= 2;
        return r;
    };
    // Destinations at the coarsest level where σ spans levelSigmaRatio texels (the result
    // is smooth there), sources at the coarsest where it spans sourceSigmaRatio.
    const int dest = coarsest(settings.levelSigmaRatio);
    CubeMap out;
    if (dest == n) {
        out = gaussianGather(map, n, k, std::move(progress));
    } else {
        const int source = std::max(dest, coarsest(settings.sourceSigmaRatio));
        // Convolve sources → destinations with k_c, then destinations → full resolution
        // with an interpolating gaussian k_i. Splitting σ evenly between the two keeps
        // the product of the kernels widest against the destination spacing (the
        // sampling ripple is ~e^{−2π²σ_p²/h²}, σ_p² = σ_c²σ_i²/σ²), clamped to
        // 0.5–0.6 destination texels. Zonal convolutions multiply Legendre moments, so
        // k_c is chosen for A(k) = A_c·A_i·A_box, each the moment the discrete step
        // really applies (on its grids, not the continuous A of its κ).
        const double h = 2.0 / dest;
        const double sigmaI =
            std::clamp(sigma / std::sqrt(2.0), kMinInterpolationSigma * h, kMaxInterpolationSigma * h);
        const double kI = 1.0 / (sigmaI * sigmaI);
        // Where the interpolating kernel spans ≥ 4 full-resolution texels its continuous
        // moment is exact to ~10⁻⁴; narrower, it is measured on the grid.
        const double aI =
            sigmaI >= 4 * 2.0 / n ? meanCosine(kI) : discreteMeanCosine(n, faceCentreTexel(dest), kI);
        // Box-filtered sources sit at their energy centroids with their own spread added
        // to the kernel (downsampleWithCentroids), so the chain needs no box factor.
        const double aC = meanCosine(k) / aI;
        const double kC = aC < 1 ? coarseSharpnessFor(dest, aC) : 1e9;
        auto part = [&](double lo, double span) -> ProgressFn {
            if (!progress) return {};
            return [&progress, lo, span](double f) { return progress(lo + span * f); };
        };
        CubeMap coarse;
        if (source == n) {
            coarse = gaussianGather(map, dest, kC, part(0.0, 0.5));
        } else {
            const CoarseSources src = downsampleWithCentroids(map, source);
            coarse = gatherImpl(src.map, src.centroids, src.spread, dest, kC, part(0.0, 0.5));
        }
        out = gaussianGather(coarse, n, kI, part(0.5, 0.5));
    }
    // Exact energy: rescale each channel so ∫L̃ dω = ∫L dω.
    const Rgb before = map.integral(), after = out.integral();
    Rgb scale(1);
    for (int c = 0; c < 3; ++c)
        if (after[c] != 0) scale[c] = before[c] / after[c];
    out *= scale;
    return out;
}

}  // namespace envy
