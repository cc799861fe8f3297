// Box sources of the blur's gather (blur_gather.h): the texels merged into boxes where the
// light is smooth, kept in smaller boxes where it is not.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/edit/blur_gather.h"
#include "core/edit/cube_topology.h"
#include "core/util/error.h"

namespace envy::blur_detail {

using namespace record;

namespace {

constexpr int kSlots = SourceSet::kSlots;

/// Writes a box record at \p f: its centroid b relative to its tile's axis, spread V
/// (per-axis variance about the centroid, rad²), weights Ω and Ω·L, for kernel κ.
///
/// Σ_i Ω_i e^{κ(ω·ω_i − 1)} over the box is Ω·E[e^{κ(ω·X − 1)}] for X spread about the
/// centroid μ. For X a gaussian of variance V per axis in the tangent plane at μ (on the
/// sphere, X ≈ μ(1 − |x|²/2) + x), with c = ω·μ = 1 − u, the expectation is exactly
///   ln E = −κu − ln D(u) + κ²V(1 − c²)/(2D(u)),   D(u) = 1 + κVc,
/// which near μ is the gaussian widened to 1/κ_j = 1/κ + V with amplitude κ_j/κ (the 2D
/// convolution of two gaussians) but falls off more slowly away from it: a widened
/// gaussian alone is 10⁻² off there for boxes a quarter radian wide. The record's
/// exponent is its second-order Taylor expansion in u (t = |ω − μ|² = 2u): exact at μ in
/// value, slope and curvature, within O((κVu)²) over the kernel's reach.
///
/// Where every box of a set is small enough that κVu ≤ 2·10⁻³ out to the cut-off
/// (9.2V ≤ 2·10⁻³), the widened gaussian alone is as good and costs two operations less:
/// such records take the texel form (s = −κ_j·log₂e/2, weights times κ_j/κ).
void writeBox(float* f, const Vec3& b, double kappa, double spread, float omega, const Rgb& light,
              bool texelForm) {
    if (texelForm) {
        const double kj = 1.0 / (1.0 / kappa + spread);
        const float sc = float(-0.5 * kj * kLog2e), amp = float(kj / kappa);
        f[kBeta] = sc * glm::dot(b, b);
        f[kGx] = -2 * sc * b.x, f[kGy] = -2 * sc * b.y, f[kGz] = -2 * sc * b.z;
        f[kS] = sc;
        f[kOmega] = omega * amp;
        f[kR] = light.r * amp, f[kG] = light.g * amp, f[kB] = light.b * amp;
        return;
    }
    const double v = spread, d0 = 1 + kappa * v;
    const double e0 = -std::log(d0), e1 = -kappa * (1 - v) / d0,
                 e2 = kappa * kappa * v * (v * (1 + kappa) - 1) / (d0 * d0);
    f[kBeta] = glm::dot(b, b);
    f[kGx] = -2 * b.x, f[kGy] = -2 * b.y, f[kGz] = -2 * b.z;
    f[kS] = float(0.5 * e1 * kLog2e);
    f[kS2] = float(0.125 * e2 * kLog2e);
    f[kC0] = float(e0 * kLog2e);
    f[kOmega] = omega;
    f[kR] = light.r, f[kG] = light.g, f[kB] = light.b;
}

/// Moments of a box of texels: solid angle, light Σ Ω·L, and direction sums weighted by
/// solid angle and by luminance·solid angle.
struct BoxMoments {
    float omega = 0, weight = 0;
    Vec3 light{0}, geo{0}, lum{0};

    void add(const BoxMoments& o) {
        omega += o.omega, weight += o.weight, light += o.light, geo += o.geo, lum += o.lum;
    }
    Rgb mean() const { return Rgb(light) / omega; }
    /// Its light at its energy centroid (the geometric one where it is dark) and its
    /// spread about it. For unit vectors E|ω − μ|² = 1 − |E ω|² (μ the normalised mean):
    /// the 2D angular variance, half of it per axis.
    void centroid(Vec3& dir, double& spread) const {
        const bool lit = weight > 0 && glm::length(lum) > 0;
        place(lit ? DVec3(lum) / double(weight) : DVec3(geo) / double(omega), dir, spread);
    }
    /// Its solid angle alone: the geometric centroid and spread.
    void geometric(Vec3& dir, double& spread) const { place(DVec3(geo) / double(omega), dir, spread); }
    /// Whether one record can carry both its light and its solid angle: the energy
    /// centroid and spread close to the geometric ones (against the box's own spread).
    bool mergeable() const {
        Vec3 a, b;
        double va, vb;
        centroid(a, va);
        geometric(b, vb);
        return glm::dot(a - b, a - b) <= 0.01 * vb && std::abs(va - vb) <= 0.1 * vb;
    }

private:
    static void place(const DVec3& mean, Vec3& dir, double& spread) {
        dir = Vec3(glm::normalize(mean));
        spread = std::max(0.0, 0.5 * (1.0 - glm::dot(mean, mean)));
    }
};

/// Box moments of every halving level from \p finest (dividing the map's resolution) up
/// to \p coarsest, in CubeMap order: levels[0] is the finest.
std::vector<std::vector<BoxMoments>> pyramid(const CubeMap& map, int finest, int coarsest) {
    const int n = map.faceRes(), f = n / finest;
    const CubeGeometry& g = map.geometry();
    std::vector<std::vector<BoxMoments>> levels(
        1, std::vector<BoxMoments>(size_t(kFaceCount) * finest * finest));
    tbb::parallel_for(0, kFaceCount * finest, [&](int row) {
        const int face = row / finest, j = row % finest;
        for (int i = 0; i < finest; ++i) {
            BoxMoments& m = levels[0][(size_t(face) * finest + j) * finest + i];
            for (int v = 0; v < f; ++v)
                for (int u = 0; u < f; ++u) {
                    const size_t k = (size_t(face) * n + size_t(j * f + v)) * n + size_t(i * f + u);
                    const float o = g.solidAngles[k], e = luminance(map[k]) * o;
                    m.omega += o, m.weight += e;
                    m.light += map[k] * o;
                    m.geo += g.directions[k] * o;
                    m.lum += g.directions[k] * e;
                }
        }
    });
    for (int r = finest / 2; r >= coarsest; r /= 2) {
        const std::vector<BoxMoments>& fine = levels.back();
        std::vector<BoxMoments> coarse(size_t(kFaceCount) * r * r);
        tbb::parallel_for(0, kFaceCount * r, [&](int row) {
            const int face = row / r, j = row % r;
            for (int i = 0; i < r; ++i)
                for (int v = 0; v < 2; ++v)
                    for (int u = 0; u < 2; ++u)
                        coarse[(size_t(face) * r + j) * r + i].add(
                            fine[(size_t(face) * 2 * r + size_t(2 * j + v)) * 2 * r + size_t(2 * i + u)]);
        });
        levels.push_back(std::move(coarse));
    }
    return levels;
}

/// Quadtree refinement. A box is one record where the light is smooth around it: for it
/// and its four edge neighbours (seamless across faces), every channel's second
/// differences across the neighbours, and the four children's departures from the linear
/// trend, are within tolerance × the channel's largest value there. Elsewhere its children
/// are refined in turn, down to the finest level. Gradients cost one record per box;
/// edges, suns and detail — and the light right next to them, which a kernel centred there
/// still reads — are carried by small boxes. (A box's error is second order in the light's
/// departure from linear over it.)
class Refiner {
public:
    /// \p single: the finest level is the texels, each a point carrying its light and
    /// solid angle.
    Refiner(const std::vector<std::vector<BoxMoments>>& levels, int finest, float tolerance, bool single)
        : levels_(levels), finest_(finest), tolerance_(tolerance), single_(single) {
        for (int r = finest; topology_.size() < levels.size(); r /= 2)
            topology_.push_back(&CubeTopology::of(r));
        local_.resize(levels.size());
        for (size_t index = 1; index < levels.size(); ++index) {
            local_[index].resize(levels[index].size());
            tbb::parallel_for(uint32_t(0), uint32_t(levels[index].size()), [&](uint32_t box) {
                local_[index][box] = locallySmooth(finest >> index, index, box);
            });
        }
    }

    /// Calls \p emit(moments, split) for the boxes that carry box \p box of level \p res:
    /// split where a box of the finest level cannot carry its light and its solid angle
    /// in one record (a lone bright texel would pull its box's normalisation to itself).
    template <class F>
    void refine(int res, uint32_t box, F&& emit) const {
        size_t index = 0;
        for (int r = finest_; r > res; r /= 2) ++index;
        const BoxMoments& m = levels_[index][box];
        if (res == finest_) {
            emit(m, !single_ && !m.mergeable());
        } else if (smooth(index, box)) {
            emit(m, false);
        } else {
            const uint32_t face = box / uint32_t(res * res), j = box / res % res, i = box % res;
            for (uint32_t v = 0; v < 2; ++v)
                for (uint32_t u = 0; u < 2; ++u)
                    refine(2 * res, (face * 2 * res + 2 * j + v) * 2 * res + 2 * i + u, emit);
        }
    }

private:
    bool smooth(size_t index, uint32_t box) const {
        if (!local_[index][box]) return false;
        for (uint32_t nb : topology_[index]->neighbours(box))
            if (!local_[index][nb]) return false;
        return true;
    }
    bool locallySmooth(int res, size_t index, uint32_t box) const {
        const auto& level = levels_[index];
        const auto& nb = topology_[index]->neighbours(box);
        const Rgb c = level[box].mean(), w = level[nb[0]].mean(), e = level[nb[1]].mean(),
                  s = level[nb[2]].mean(), n = level[nb[3]].mean();
        const Rgb top = glm::max(glm::max(glm::max(c, w), glm::max(e, s)), n);
        Rgb worst = glm::max(glm::abs(w - 2.0f * c + e), glm::abs(s - 2.0f * c + n));
        // The children (at ±¼ box) against the linear trend through the neighbours.
        const auto& finer = levels_[index - 1];
        const uint32_t face = box / uint32_t(res * res), j = box / res % res, i = box % res;
        const Rgb di = 0.125f * (e - w), dj = 0.125f * (n - s);
        for (uint32_t v = 0; v < 2; ++v)
            for (uint32_t u = 0; u < 2; ++u) {
                const Rgb child = finer[(face * 2 * res + 2 * j + v) * 2 * res + 2 * i + u].mean();
                worst = glm::max(worst, glm::abs(child - (c + (u ? di : -di) + (v ? dj : -dj))));
            }
        for (int ch = 0; ch < 3; ++ch)
            if (!(worst[ch] <= tolerance_ * top[ch])) return false;
        return true;
    }

    const std::vector<std::vector<BoxMoments>>& levels_;
    std::vector<const CubeTopology*> topology_;
    std::vector<std::vector<uint8_t>> local_;  ///< per level, each box's own test
    int finest_;
    float tolerance_;
    bool single_;
};

}  // namespace

SourceSet adaptiveSources(const CubeMap& fine, int level, int fineLevel, double kappa, float tolerance) {
    const int n = fine.faceRes();
    if (n % fineLevel != 0 || fineLevel % level != 0 || fineLevel > 8 * level)
        throw Error("blur", "box levels must divide the map's resolution and be at most 8× apart");
    const auto levels = pyramid(fine, fineLevel, level);
    const Refiner refiner(levels, fineLevel, tolerance, fineLevel == n);
    const CubeTiles& tiles = CubeTiles::of(level);
    const int per = tiles.tileSize() * tiles.tileSize();
    // Each tile's boxes (refined once), packed after a prefix sum over their record counts
    // (at most 8² boxes of two records for one box of `level`: a byte).
    std::vector<std::vector<std::pair<const BoxMoments*, bool>>> refined(tiles.tileCount());
    std::vector<std::array<uint8_t, kSlots>> counts(tiles.tileCount());
    tbb::parallel_for(uint32_t(0), uint32_t(tiles.tileCount()), [&](uint32_t tile) {
        for (int q = 0; q < per; ++q) {
            uint32_t c = 0;
            refiner.refine(level, tiles.texels(tile)[q], [&](const BoxMoments& m, bool split) {
                refined[tile].emplace_back(&m, split);
                c += split ? 2 : 1;
            });
            counts[tile][q] = uint8_t(c);
        }
    });
    SourceSet s = emptySet(level, kappa);
    uint32_t records = 0;
    for (uint32_t tile = 0; tile < tiles.tileCount(); ++tile) {
        uint32_t* first = &s.ownFirstRecord[size_t(tile) * (kSlots + 1)];
        for (int q = 0; q < per; ++q) {
            first[q] = records;
            records += counts[tile][q];
        }
        for (int q = per; q <= kSlots; ++q) first[q] = records;
    }
    s.records.reset(new float[std::max<size_t>(1, records) * kRecordFloats]);
    // The widest box of the set: a uniform one of the coarsest level (box spreads only
    // shrink as light concentrates), its spread from the moments of the widest box there.
    double widestBox = 0;
    for (const BoxMoments& m : levels.back()) {
        Vec3 dir;
        double spread;
        m.geometric(dir, spread);
        widestBox = std::max(widestBox, spread);
    }
    const bool texelForm = 9.2 * widestBox <= 2e-3;
    s.boxes = !texelForm;
    std::vector<float> widest(tiles.tileCount(), 0.0f);
    tbb::parallel_for(uint32_t(0), uint32_t(tiles.tileCount()), [&](uint32_t tile) {
        const Vec3 axis = tiles.cone(tile).axis;
        const uint32_t* first = &s.firstRecord[size_t(tile) * (kSlots + 1)];
        std::vector<Vec3> points;
        size_t next = 0;
        auto write = [&](uint32_t& r, const Vec3& dir, double spread, float omega, const Rgb& light) {
            writeBox(&s.records[size_t(r++) * kRecordFloats], dir - axis, kappa, spread, omega, light,
                     texelForm);
            widest[tile] = std::max(widest[tile], float(spread));
            points.push_back(dir);
        };
        for (int q = 0; q < per; ++q) {
            points.clear();
            for (uint32_t r = first[q]; r < first[q + 1]; ++next) {
                const auto& [m, split] = refined[tile][next];
                if (m->light != Vec3(0)) s.tileIsDark[tile] = 0;
                Vec3 dir;
                double spread;
                m->centroid(dir, spread);
                write(r, dir, spread, split ? 0.0f : m->omega, Rgb(m->light));
                if (split) {
                    m->geometric(dir, spread);
                    write(r, dir, spread, m->omega, Rgb(0));
                }
            }
            bound(points, &s.ownBounds[size_t(tile) * 4 * kSlots], q);
        }
    });
    for (float w : widest) s.widestVariance = std::max(s.widestVariance, w);
    boundTiles(s);
    s.nearest = &fine;
    return s;
}

}  // namespace envy::blur_detail
