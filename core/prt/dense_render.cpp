#include "core/prt/dense_render.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <string>

#include "core/envmap/convert.h"
#include "core/util/error.h"

namespace envy {

namespace {

using Clock = std::chrono::steady_clock;

// Σ_j row[j]·light[j] per channel. Rgb is three packed floats, so both are float arrays of
// 3·n; 48 running sums (a multiple of 3 and of the vector width) vectorise cleanly and keep
// the float rounding error ~√(n/16) smaller than one running sum would.
Rgb dot(const float* row, const float* light, size_t n3) {
    constexpr size_t W = 48;
    float acc[W] = {};
    size_t k = 0;
    for (; k + W <= n3; k += W)
        for (size_t q = 0; q < W; ++q) acc[q] += row[k + q] * light[k + q];
    for (size_t q = 0; k < n3; ++k, ++q) acc[q] += row[k] * light[k];
    Rgb s(0);
    for (size_t q = 0; q < W; ++q) s[int(q % 3)] += acc[q];
    return s;
}

}  // namespace

std::vector<ImageRgb> renderDense(const TransportSource& source, std::span<const CubeMap> maps,
                                  ProgressFn progress, DenseTiming* timing) {
    const int n = source.lightFaceRes();
    std::vector<CubeMap> lights;
    lights.reserve(maps.size());
    for (const CubeMap& m : maps) lights.push_back(m.faceRes() == n ? m : resample(m, n));
    std::vector<ImageRgb> out(maps.size(), ImageRgb(source.width(), source.height()));
    const size_t texels = source.texelCount();
    double multiplyMs = 0;
    const auto t0 = Clock::now();
    source.forEachBlock(
        [&](uint32_t first, uint32_t count, std::span<const Rgb> rows) {
            if (rows.size() != size_t(count) * texels)
                throw Error("prt", "transport block of " + std::to_string(rows.size()) + " values for " +
                                       std::to_string(count) + " rows of " + std::to_string(texels));
            const auto m0 = Clock::now();
            tbb::parallel_for(tbb::blocked_range<uint32_t>(0, count, 4), [&](const auto& r) {
                for (uint32_t q = r.begin(); q < r.end(); ++q) {
                    const float* row = &rows[size_t(q) * texels].x;
                    for (size_t l = 0; l < lights.size(); ++l)
                        out[l].pixels[first + q] = dot(row, &lights[l].texels()[0].x, 3 * texels);
                }
            });
            multiplyMs += std::chrono::duration<double, std::milli>(Clock::now() - m0).count();
        },
        std::move(progress));
    if (timing) {
        timing->wallMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        timing->multiplyMs = multiplyMs;
    }
    return out;
}

ImageRgb renderDense(const TransportSource& source, const CubeMap& map, ProgressFn progress) {
    return std::move(renderDense(source, std::span<const CubeMap>(&map, 1), std::move(progress))[0]);
}

double relativeL2Error(const ImageRgb& a, const ImageRgb& reference) {
    if (a.width != reference.width || a.height != reference.height)
        throw Error("prt", "relativeL2Error: image " + std::to_string(a.width) + "×" +
                               std::to_string(a.height) + " vs reference " + std::to_string(reference.width) +
                               "×" + std::to_string(reference.height));
    double num = 0, den = 0;
    for (size_t p = 0; p < a.pixels.size(); ++p)
        for (int c = 0; c < 3; ++c) {
            const double d = double(a.pixels[p][c]) - double(reference.pixels[p][c]);
            num += d * d;
            den += double(reference.pixels[p][c]) * double(reference.pixels[p][c]);
        }
    if (den == 0) return num == 0 ? 0 : INFINITY;
    return std::sqrt(num / den);
}

}  // namespace envy
