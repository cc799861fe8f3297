#include "core/edit/stroke_transport.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <map>
#include <memory>
#include <mutex>

#include "core/edit/cube_topology.h"
#include "core/edit/simd.h"
#include "core/envmap/convert.h"
#include "core/util/error.h"

namespace envy {

namespace {

/// Bilinear taps from light resolution N to every texel of edit resolution M (M ≥ N),
/// built once per pair: the interpolation weights do not depend on the data.
struct UpsampleTable {
    std::vector<BilinearTaps> taps;
};

const UpsampleTable& upsampleTable(int n, int m) {
    static std::mutex mutex;
    static std::map<std::pair<int, int>, std::unique_ptr<UpsampleTable>> tables;
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = tables[{n, m}];
    if (!slot) {
        auto t = std::make_unique<UpsampleTable>();
        const CubeTopology& light = CubeTopology::of(n);
        const auto& dirs = CubeGeometry::of(m).directions;
        t->taps.resize(dirs.size());
        tbb::parallel_for(size_t(0), dirs.size(), [&](size_t k) { t->taps[k] = light.bilinear(dirs[k]); });
        slot = std::move(t);
    }
    return *slot;
}

}  // namespace

CubeMap transportDensity(std::span<const Rgb> rows, int n, int m) {
    const CubeGeometry& light = CubeGeometry::of(n);
    if (rows.size() != light.solidAngles.size())
        throw Error("transportDensity: " + std::to_string(rows.size()) +
                    " row entries for light resolution " + std::to_string(n));
    CubeMap out(m);
    if (m >= n) {
        // Density at light texel centres, then bilinear between centres (§3.1 upsampling;
        // the lead's note: compare L·t at any resolution, so interpolate t, not T).
        std::vector<Rgb> density(rows.size());
        for (size_t j = 0; j < rows.size(); ++j) density[j] = rows[j] / light.solidAngles[j];
        const UpsampleTable& table = upsampleTable(n, m);
        tbb::parallel_for(size_t(0), out.texelCount(), [&](size_t k) {
            const BilinearTaps& t = table.taps[k];
            out[k] = density[t.index[0]] * t.weight[0] + density[t.index[1]] * t.weight[1] +
                     density[t.index[2]] * t.weight[2] + density[t.index[3]] * t.weight[3];
        });
        return out;
    }
    if (n % m != 0)
        throw Error("transportDensity: light resolution " + std::to_string(n) +
                    " is not a multiple of edit resolution " + std::to_string(m));
    // Coarser edit grid: sum the integrated rows of the children, divide by the parent's
    // solid angle (the mean density over the parent).
    const int f = n / m;
    const CubeGeometry& edit = CubeGeometry::of(m);
    tbb::parallel_for(0, kFaceCount * m, [&](int row) {
        const int face = row / m, j = row % m;
        for (int i = 0; i < m; ++i) {
            glm::dvec3 sum(0);
            for (int v = 0; v < f; ++v)
                for (int u = 0; u < f; ++u)
                    sum += glm::dvec3(rows[(size_t(face) * n + size_t(j * f + v)) * n + size_t(i * f + u)]);
            const size_t k = (size_t(face) * m + size_t(j)) * m + size_t(i);
            out[k] = Rgb(sum / double(edit.solidAngles[k]));
        }
    });
    return out;
}

namespace {

/// What of a pixel's row is the scene's (see the header).
struct PixelPart {
    uint32_t pixel;
    int32_t missTexel;  ///< −1: the row is all scene; else the light texel its misses saw
    float missed;       ///< 1 − coverage: the weight the misses put on missTexel
    float coverage;
};

}  // namespace

StrokeTransport averageTransport(const TransportSource& transport, std::span<const uint32_t> pixels,
                                 int editFaceRes, ProgressFn progress, const Camera* camera, const std::string& where) {
    if (pixels.empty()) throw Error(where, "no pixels to average");
    const size_t count = transport.pixelCount();
    if (camera && (camera->width != transport.width() || camera->height != transport.height()))
        throw Error(where, "the camera's image is " + std::to_string(camera->width) + "x" +
                               std::to_string(camera->height) + ", the transport's " +
                               std::to_string(transport.width()) + "x" + std::to_string(transport.height()));
    const CubeMap lightProbe(transport.lightFaceRes());  // texelIndexOf() at the rows' resolution
    StrokeTransport out;
    out.strokePixels = pixels.size();
    std::vector<PixelPart> parts;
    parts.reserve(pixels.size());
    for (uint32_t p : pixels) {
        if (p >= count)
            throw Error(where, "pixel " + std::to_string(p) + " is outside the " + std::to_string(transport.width()) +
                                   "x" + std::to_string(transport.height()) + " image");
        const float c = transport.pixel(p).coverage;
        if (!(c > 0)) {
            ++out.missedPixels;
            continue;
        }
        if (c >= 1) {
            parts.push_back({p, -1, 0.0f, 1.0f});
            continue;
        }
        // An edge pixel: its missed sub-samples saw one light texel if its corner rays do.
        if (!camera) {
            ++out.unresolvedEdgePixels;
            continue;
        }
        const float x = float(p % uint32_t(transport.width())), y = float(p / uint32_t(transport.width()));
        const size_t j = lightProbe.texelIndexOf(camera->rayDirection(x, y));
        const bool oneTexel = lightProbe.texelIndexOf(camera->rayDirection(x + 1, y)) == j &&
                              lightProbe.texelIndexOf(camera->rayDirection(x, y + 1)) == j &&
                              lightProbe.texelIndexOf(camera->rayDirection(x + 1, y + 1)) == j;
        if (!oneTexel) {
            ++out.unresolvedEdgePixels;
            continue;
        }
        parts.push_back({p, int32_t(j), 1.0f - c, c});
    }
    if (parts.empty())
        throw Error(where, "none of the " + std::to_string(pixels.size()) +
                               " pixels the strokes cover sees the scene (" + std::to_string(out.missedPixels) +
                               " see only the environment map behind it" +
                               (out.unresolvedEdgePixels ? ", " + std::to_string(out.unresolvedEdgePixels) +
                                                           " are edge pixels whose sky part cannot be located"
                                                     : std::string()) +
                               "): draw them on the object");
    const size_t texels = transport.texelCount();
    const size_t floats = 3 * texels;

    struct Scratch {
        std::vector<float> sum;
        std::vector<Rgb> row;
    };
    tbb::enumerable_thread_specific<Scratch> scratch([&] {
        return Scratch{std::vector<float>(floats + 8, 0.0f), std::vector<Rgb>(texels)};
    });
    ProgressTracker tracker(std::move(progress), parts.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, parts.size(), 8),
                      [&](const tbb::blocked_range<size_t>& r) {
                          Scratch& s = scratch.local();
                          for (size_t q = r.begin(); q != r.end(); ++q) {
                              if (tracker.cancelled()) return;
                              const PixelPart& part = parts[q];
                              transport.readRow(part.pixel, s.row);
                              if (part.missTexel >= 0) {  // S_x = T_x − (1 − c)·e_j
                                  Rgb& t = s.row[size_t(part.missTexel)];
                                  t = glm::max(t - Rgb(part.missed), Rgb(0));
                              }
                              const float* src = &s.row[0].x;
                              float* dst = s.sum.data();
                              size_t i = 0;
                              for (; i + simd::kWidth <= floats; i += simd::kWidth)
                                  simd::store(dst + i, simd::load(dst + i) + simd::load(src + i));
                              for (; i < floats; ++i) dst[i] += src[i];
                              tracker.advance();
                          }
                      });
    tracker.throwIfCancelled();

    out.pixels.reserve(parts.size());
    for (const PixelPart& part : parts) {
        out.pixels.push_back(part.pixel);
        out.coverage += double(part.coverage);
    }
    out.lightFaceRes = transport.lightFaceRes();
    out.rows.assign(texels, Rgb(0));
    // Per-thread float partial sums (a few hundred rows each), combined in double.
    std::vector<double> total(floats, 0.0);
    for (const Scratch& s : scratch)
        for (size_t i = 0; i < floats; ++i) total[i] += s.sum[i];
    const double inv = 1.0 / out.coverage;  // the mean over the sub-samples that hit
    for (size_t j = 0; j < texels; ++j)
        out.rows[j] =
            Rgb(float(total[3 * j] * inv), float(total[3 * j + 1] * inv), float(total[3 * j + 2] * inv));
    out.density = transportDensity(out.rows, out.lightFaceRes, editFaceRes);
    return out;
}

std::string droppedPixelsNote(const StrokeTransport& t, const std::string& group) {
    const size_t dropped = t.missedPixels + t.unresolvedEdgePixels;
    if (dropped == 0) return "";
    std::string why;
    if (t.missedPixels) why = std::to_string(t.missedPixels) + " see only the environment map";
    if (t.unresolvedEdgePixels)
        why += (why.empty() ? "" : ", ") + std::to_string(t.unresolvedEdgePixels) +
               " are edge pixels whose sky part cannot be located (it spans light texels)";
    return std::to_string(dropped) + " of " + std::to_string(t.strokePixels) + " pixels of the " + group +
           " strokes were left out of their average transport, which counts only what hits the scene (" + why +
           ")";
}

CubeMap mapAtLightResolution(const CubeMap& map, int n) {
    if (map.faceRes() == n) return map;
    if (map.faceRes() > n && map.faceRes() % n == 0) return downsample(map, n);
    return resample(map, n);
}

Rgb renderWithRows(std::span<const Rgb> rows, const CubeMap& mapAtN) {
    if (rows.size() != mapAtN.texelCount())
        throw Error("renderWithRows: " + std::to_string(rows.size()) + " row entries for a map of " +
                    std::to_string(mapAtN.texelCount()) + " texels");
    glm::dvec3 sum(0);
    for (size_t j = 0; j < rows.size(); ++j) sum += glm::dvec3(rows[j]) * glm::dvec3(mapAtN[j]);
    return Rgb(sum);
}

Vec3 maxTransportDirection(const CubeMap& density) {
    size_t best = 0;
    float bestValue = -1;
    for (size_t k = 0; k < density.texelCount(); ++k)
        if (const float v = luminance(density[k]); v > bestValue) {
            bestValue = v;
            best = k;
        }
    // Sub-texel refinement: the centroid of the texels within two steps of the peak
    // (across face edges), weighted by how far each rises above half the peak.
    const CubeTopology& topo = CubeTopology::of(density.faceRes());
    std::vector<uint32_t> near{uint32_t(best)};
    for (uint32_t a : topo.neighbours(uint32_t(best))) {
        near.push_back(a);
        for (uint32_t b : topo.neighbours(a)) near.push_back(b);
    }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    Vec3 sum(0);
    for (uint32_t k : near)
        sum += density.direction(k) * std::max(0.0f, luminance(density[k]) - 0.5f * bestValue);
    return glm::length(sum) > 0 ? glm::normalize(sum) : density.direction(best);
}

}  // namespace envy
