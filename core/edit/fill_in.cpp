#include "core/edit/fill_in.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "core/edit/cube_topology.h"
#include "core/edit/simd.h"
#include "core/util/error.h"

namespace envy {

namespace {

/// Boundary texels of every component, structure-of-arrays, each component's block
/// padded to a multiple of 8 entries with weight 0.
struct Boundaries {
    std::vector<uint32_t> offset;  ///< block of component c: [offset[c], offset[c+1])
    std::vector<float> x, y, z, valid, r, g, b;

    void push(const Vec3& d, const Rgb& l, float v) {
        x.push_back(d.x);
        y.push_back(d.y);
        z.push_back(d.z);
        valid.push_back(v);
        r.push_back(l.r);
        g.push_back(l.g);
        b.push_back(l.b);
    }
};

/// Fills the channels in \p channelMask (bit c = channel c) of \p out for one mask.
void interpolateOneMask(const CubeMap& map, std::span<const uint8_t> selected, unsigned channelMask,
                        CubeMap& out, ProgressTracker& tracker) {
    const int n = map.faceRes();
    const CubeTopology& topo = CubeTopology::of(n);
    const Components comps = connectedComponents(n, selected);
    if (comps.count == 0) return;

    // Interior texels grouped by component (counting sort by label).
    std::vector<uint32_t> start(size_t(comps.count) + 1, 0);
    for (int32_t l : comps.label)
        if (l >= 0) ++start[size_t(l) + 1];
    for (size_t c = 0; c < size_t(comps.count); ++c) start[c + 1] += start[c];
    std::vector<uint32_t> interior(start.back());
    {
        std::vector<uint32_t> fill(start.begin(), start.end() - 1);
        for (uint32_t k = 0; k < comps.label.size(); ++k)
            if (comps.label[k] >= 0) interior[fill[size_t(comps.label[k])]++] = k;
    }

    // §3.1: boundary = unselected texels edge-adjacent to the component.
    Boundaries bnd;
    bnd.offset.push_back(0);
    std::vector<int32_t> seen(comps.label.size(), -1);
    for (int32_t c = 0; c < comps.count; ++c) {
        for (uint32_t q = start[size_t(c)]; q < start[size_t(c) + 1]; ++q)
            for (uint32_t m : topo.neighbours(interior[q]))
                if (!selected[m] && seen[m] != c) {
                    seen[m] = c;
                    bnd.push(topo.directions()[m], map[m], 1.0f);
                }
        while ((bnd.x.size() - bnd.offset.back()) % simd::kWidth != 0) bnd.push(Vec3(0, 0, 1), Rgb(0), 0.0f);
        bnd.offset.push_back(uint32_t(bnd.x.size()));
    }

    // Below half a texel the sine only comes from near-antipodal boundary texels.
    const float sinFloor2 = 1.0f / (float(n) * float(n));
    const float* dx = topo.dirX().data();
    const float* dy = topo.dirY().data();
    const float* dz = topo.dirZ().data();
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, interior.size(), 64), [&](const tbb::blocked_range<size_t>& range) {
            if (tracker.cancelled()) return;
            for (size_t q = range.begin(); q != range.end(); ++q) {
                const uint32_t k = interior[q];
                const int32_t c = comps.label[k];
                const uint32_t b0 = bnd.offset[size_t(c)], b1 = bnd.offset[size_t(c) + 1];
                if (b0 == b1) continue;  // no boundary: the mask covers the sphere
                const simd::fv px = simd::splat(dx[k]), py = simd::splat(dy[k]), pz = simd::splat(dz[k]);
                simd::fv sw = simd::splat(0), sr = sw, sg = sw, sb = sw;
                for (uint32_t i = b0; i < b1; i += simd::kWidth) {
                    const simd::fv bx = simd::load(&bnd.x[i]), by = simd::load(&bnd.y[i]),
                                   bz = simd::load(&bnd.z[i]);
                    // sin(ω, ω') = |ω × ω'|
                    const simd::fv cx = py * bz - pz * by, cy = pz * bx - px * bz, cz = px * by - py * bx;
                    const simd::fv s2 = simd::max(cx * cx + cy * cy + cz * cz, simd::splat(sinFloor2));
                    const simd::fv w = simd::load(&bnd.valid[i]) * simd::rsqrt(s2);
                    sw += w;
                    sr += w * simd::load(&bnd.r[i]);
                    sg += w * simd::load(&bnd.g[i]);
                    sb += w * simd::load(&bnd.b[i]);
                }
                const float inv = 1.0f / simd::sum(sw);
                const Rgb hat(simd::sum(sr) * inv, simd::sum(sg) * inv, simd::sum(sb) * inv);
                for (int ch = 0; ch < 3; ++ch)
                    if (channelMask & (1u << ch)) out[k][ch] = hat[ch];
            }
            tracker.advance(range.size());
        });
}

}  // namespace

CubeMap fillInInterpolant(const CubeMap& map, const CubeMap& mask, ProgressFn progress) {
    if (mask.faceRes() != map.faceRes()) throw Error("fill-in", "the mask and the map differ in resolution");
    const size_t count = map.texelCount();
    std::array<std::vector<uint8_t>, 3> sel;
    size_t work = 0;
    for (int ch = 0; ch < 3; ++ch) {
        sel[ch].resize(count);
        for (size_t k = 0; k < count; ++k) {
            sel[ch][k] = mask[k][ch] > 0.5f;
            work += sel[ch][k];
        }
    }
    CubeMap out(map.faceRes());
    ProgressTracker tracker(std::move(progress), std::max<size_t>(work, 1));
    // Channels with identical masks (all three in luminance mode) share one pass.
    unsigned done = 0;
    for (int ch = 0; ch < 3; ++ch) {
        if (done & (1u << ch)) continue;
        unsigned group = 1u << ch;
        for (int other = ch + 1; other < 3; ++other)
            if (!(done & (1u << other)) && sel[other] == sel[ch]) group |= 1u << other;
        done |= group;
        interpolateOneMask(map, sel[ch], group, out, tracker);
        tracker.throwIfCancelled();
    }
    return out;
}

Layers fillIn(const Layers& layers, const CubeMap& mask, ProgressFn progress) {
    const CubeMap total = layers.sum();
    const CubeMap hat = fillInInterpolant(total, mask, std::move(progress));
    Layers out;
    out.context = layers.context;
    out.background = layers.background;
    for (size_t k = 0; k < total.texelCount(); ++k)
        for (int ch = 0; ch < 3; ++ch)
            if (mask[k][ch] > 0.5f)
                out.background[k][ch] = std::min(total[k][ch], hat[k][ch]);  // Lb = min(L, L̂)
    exactComplement(total, out.background, out.foreground);                  // Lf = L − Lb, sum exact
    return out;
}

}  // namespace envy
