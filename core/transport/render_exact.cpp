#include "core/transport/render_exact.h"

#include <tbb/parallel_for.h>

#include <string>

#include "core/envmap/convert.h"

namespace envy {

namespace {

/// Σ_j t_j·L_j per channel. Float partial sums in a few independent lanes: rows of up to
/// 6·128² terms, and the error stays at float rounding of the largest partial sums.
inline Rgb dotRow(std::span<const Rgb> row, std::span<const Rgb> light) {
    constexpr size_t kLanes = 4;
    Rgb acc[kLanes] = {Rgb(0), Rgb(0), Rgb(0), Rgb(0)};
    const size_t n = row.size();
    size_t j = 0;
    for (; j + kLanes <= n; j += kLanes)
        for (size_t l = 0; l < kLanes; ++l) acc[l] += row[j + l] * light[j + l];
    for (; j < n; ++j) acc[0] += row[j] * light[j];
    return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

void requireResolution(const TransportSource& t, const CubeMap& light, const char* where) {
    if (light.faceRes() != t.lightFaceRes())
        throw Error(where, "light map face resolution " + std::to_string(light.faceRes()) +
                               " does not match the transport's " + std::to_string(t.lightFaceRes()));
}

}  // namespace

CubeMap lightForTransport(const CubeMap& env, int faceRes) {
    if (env.empty()) throw Error("renderExact", "the environment map is empty");
    if (env.faceRes() == faceRes) return env;
    // resample() box-filters exactly for integer shrink factors and resamples otherwise.
    return resample(env, faceRes);
}

ImageRgb renderExact(const TransportSource& transport, const CubeMap& env, ProgressFn progress) {
    const CubeMap light = lightForTransport(env, transport.lightFaceRes());
    ImageRgb out(transport.width(), transport.height());
    const size_t texels = transport.texelCount();
    const std::span<const Rgb> l = light.texels();
    transport.forEachBlock(
        [&](uint32_t first, uint32_t count, std::span<const Rgb> rows) {
            tbb::parallel_for(uint32_t(0), count, [&](uint32_t q) {
                out.pixels[first + q] = dotRow(rows.subspan(size_t(q) * texels, texels), l);
            });
        },
        std::move(progress));
    return out;
}

std::vector<Rgb> renderExactRows(const TransportSource& transport, const CubeMap& light,
                                 std::span<const uint32_t> pixels) {
    requireResolution(transport, light, "renderExactRows");
    std::vector<Rgb> out(pixels.size());
    const size_t texels = transport.texelCount();
    tbb::parallel_for(size_t(0), pixels.size(), [&](size_t i) {
        if (pixels[i] >= transport.pixelCount())
            throw Error("renderExactRows", "pixel " + std::to_string(pixels[i]) + " is outside the " +
                                               std::to_string(transport.width()) + "×" +
                                               std::to_string(transport.height()) + " image");
        std::vector<Rgb> row(texels);
        transport.readRow(pixels[i], row);
        out[i] = dotRow(row, light.texels());
    });
    return out;
}

}  // namespace envy
