#include "core/edit/blur.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "core/edit/blur_gather.h"
#include "core/edit/cube_topology.h"
#include "core/util/error.h"

namespace envy {

namespace {

/// Boxes are at most this wide (radians at the face centre), however wide the kernel: a
/// box's record models its light as a small gaussian patch on the sphere, which stops
/// holding to 10⁻³ for boxes much beyond a quarter radian.
constexpr double kWidestBox = 0.25;
/// Kernels wider than this many texels of a coarser level are evaluated at that level and
/// interpolated bilinearly: the interpolation's error, (h/σ)²/8 of the curvature, is then
/// 5·10⁻⁴ even for a point light, and far less for extended light (k ≲ 5 at 128²).
constexpr double kInterpolatedSigma = 16;

/// Seamless bilinear taps of every texel of resolution \p fine into resolution \p coarse,
/// built once per pair (CubeTopology::bilinear is too slow to call per texel per blur).
const std::vector<BilinearTaps>& upsamplingTaps(int coarse, int fine) {
    static std::mutex mutex;
    static std::map<std::pair<int, int>, std::unique_ptr<std::vector<BilinearTaps>>> cache;
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[{coarse, fine}];
    if (!slot) {
        const CubeTopology& topo = CubeTopology::of(coarse);
        const auto& dirs = CubeGeometry::of(fine).directions;
        slot = std::make_unique<std::vector<BilinearTaps>>(dirs.size());
        tbb::parallel_for(size_t(0), dirs.size(), [&](size_t k) { (*slot)[k] = topo.bilinear(dirs[k]); });
    }
    return *slot;
}

CubeMap upsample(const CubeMap& coarse, int fine) {
    const auto& taps = upsamplingTaps(coarse.faceRes(), fine);
    CubeMap out(fine);
    tbb::parallel_for(size_t(0), out.texelCount(), [&](size_t k) {
        const BilinearTaps& t = taps[k];
        out[k] = coarse[t.index[0]] * t.weight[0] + coarse[t.index[1]] * t.weight[1] +
                 coarse[t.index[2]] * t.weight[2] + coarse[t.index[3]] * t.weight[3];
    });
    return out;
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

CubeMap gaussianGather(const CubeMap& src, int destRes, double kappa, ProgressFn progress) {
    if (!(kappa > 0) || !std::isfinite(kappa)) throw Error("blur", "the kernel sharpness k must be positive");
    return blur_detail::gather(blur_detail::texelSources(src, kappa), destRes, std::move(progress));
}

CubeMap blurMap(const CubeMap& map, double k, ProgressFn progress, const BlurSettings& settings) {
    if (!(k > 0) || !std::isfinite(k))
        throw Error("blur", "the kernel sharpness k must be positive (size 1/k)");
    const int n = map.faceRes();
    const double sigma = 1.0 / std::sqrt(k);
    // Halving levels of the map (while they divide), box width h = 2/R at the face centre.
    auto coarsest = [&](auto fits) {
        int r = n;
        while (r % 2 == 0 && fits(2.0 / (r / 2))) r /= 2;
        return r;
    };
    // Boxes the kernel resolves (a box's own spread, a uniform square of side h: h²/12 per
    // axis, widens its kernel), at most kWidestBox wide; smaller ones where the light is
    // not smooth; destinations where the result is smooth enough to interpolate.
    const double ratio = settings.levelSigmaRatio;
    const int level = coarsest(
        [&](double h) { return h <= kWidestBox && sigma * sigma + h * h / 12 >= ratio * ratio * h * h; });
    const int detail =
        coarsest([&](double h) { return h <= kWidestBox && sigma >= settings.sourceSigmaRatio * h; });
    const int dest = coarsest([&](double h) { return sigma >= kInterpolatedSigma * h; });
    CubeMap out = level == n
                      ? blur_detail::gather(blur_detail::texelSources(map, k), n, std::move(progress))
                      : blur_detail::gather(blur_detail::adaptiveSources(
                                                map, level, std::min(8 * level, std::max(level, detail)), k,
                                                settings.smoothTolerance),
                                            dest, std::move(progress));
    if (out.faceRes() != n) out = upsample(out, n);
    // Exact energy: rescale each channel so ∫L̃ dω = ∫L dω.
    const Rgb before = map.integral(), after = out.integral();
    Rgb scale(1);
    for (int c = 0; c < 3; ++c)
        if (after[c] != 0) scale[c] = before[c] / after[c];
    out *= scale;
    return out;
}

}  // namespace envy
