#include "core/transport/background.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/transport/render_exact.h"
#include "core/util/error.h"

namespace envy {

namespace {
/// Sub-samples per axis of a pixel that missed entirely: a 3×3 box filter over its area.
constexpr int kBoxSamples = 3;
}  // namespace

SharpBackground::SharpBackground(const TransportSource& transport, const Camera& camera, int envFaceRes)
    : width_(transport.width()), height_(transport.height()), envRes_(envFaceRes), lightRes_(transport.lightFaceRes()) {
    // Which sub-samples of an edge pixel missed is not stored (only the coverage), so a
    // fully-missed pixel is redrawn as a box filter over its area and an edge pixel swaps
    // its missed fraction's coarse texel for the fine lookup along the centre direction.
    const CubeMap probe(envFaceRes), lightProbe(lightRes_);
    std::array<uint32_t, 4> index;
    std::array<float, 4> weight;
    auto addTaps = [&](const Vec3& d, float scale) {
        probe.bilinearTaps(d, index, weight);
        for (int q = 0; q < 4; ++q) {
            if (weight[size_t(q)] == 0) continue;
            // Sub-samples of one pixel often read the same texels: merge them.
            const auto first = taps_.begin() + redraws_.back().first;
            auto same = std::find_if(first, taps_.end(), [&](const Tap& t) { return t.texel == index[size_t(q)]; });
            if (same != taps_.end())
                same->weight += scale * weight[size_t(q)];
            else
                taps_.push_back({index[size_t(q)], scale * weight[size_t(q)]});
        }
    };
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            const uint32_t p = uint32_t(y) * uint32_t(width_) + uint32_t(x);
            const PixelSample& ps = transport.pixel(p);
            if (ps.coverage >= 1.0f) continue;
            redraws_.push_back({p, uint32_t(taps_.size()), 0, -1, 1.0f - ps.coverage});
            if (ps.coverage <= 0.0f) {
                const float share = 1.0f / float(kBoxSamples * kBoxSamples);
                for (int v = 0; v < kBoxSamples; ++v)
                    for (int u = 0; u < kBoxSamples; ++u)
                        addTaps(camera.rayDirection(x + (u + 0.5f) / kBoxSamples, y + (v + 0.5f) / kBoxSamples), share);
            } else {
                addTaps(ps.viewDir, 1.0f - ps.coverage);
                redraws_.back().lightTexel = int32_t(lightProbe.texelIndexOf(ps.viewDir));
            }
            redraws_.back().last = uint32_t(taps_.size());
        }
}

void SharpBackground::draw(ImageRgb& image, const CubeMap& env) const {
    if (image.width != width_ || image.height != height_)
        throw Error("background: image is " + std::to_string(image.width) + "×" + std::to_string(image.height) +
                    ", the transport " + std::to_string(width_) + "×" + std::to_string(height_));
    if (env.faceRes() != envRes_)
        throw Error("background: the map is " + std::to_string(env.faceRes()) + "² per face, the lookups were made for " +
                    std::to_string(envRes_) + "²");
    const bool anyEdge = std::any_of(redraws_.begin(), redraws_.end(), [](const Redraw& r) { return r.lightTexel >= 0; });
    const CubeMap light = anyEdge ? lightForTransport(env, lightRes_) : CubeMap();
    tbb::parallel_for(size_t(0), redraws_.size(), [&](size_t i) {
        const Redraw& r = redraws_[i];
        Rgb fine(0);
        for (uint32_t t = r.first; t < r.last; ++t) fine += env[taps_[t].texel] * taps_[t].weight;
        Rgb& out = image.pixels[r.pixel];
        out = r.lightTexel < 0 ? fine : out + fine - r.missed * light[size_t(r.lightTexel)];
    });
}

size_t SharpBackground::sizeBytes() const {
    return sizeof(*this) + redraws_.size() * sizeof(Redraw) + taps_.size() * sizeof(Tap);
}

void drawSharpBackground(ImageRgb& image, const TransportSource& transport, const Camera& camera, const CubeMap& env) {
    SharpBackground(transport, camera, env.faceRes()).draw(image, env);
}

}  // namespace envy
