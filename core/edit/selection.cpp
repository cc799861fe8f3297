#include "core/edit/selection.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "core/edit/fill_in.h"
#include "core/util/error.h"

namespace envy {

namespace {

std::string num(double v) {
    std::ostringstream s;
    s.precision(4);
    s << v;
    return s.str();
}

struct Counts {
    std::array<size_t, 3> channel{};
    size_t any = 0;
    float largest = -std::numeric_limits<float>::infinity();  ///< max of ±Δ (as compared)
};

}  // namespace

float selectionEpsilon(const CubeMap& env, float meanAlbedo, float epsScale) {
    // §3.1: "we fixed ε as 0.2·L̄·ρ̄" (per steradian: see the header).
    return epsScale * 0.2f * env.meanIntensity() * meanAlbedo;
}

Selection selectFromTransport(const CubeMap& env, StrokeTransport in, StrokeTransport out,
                              const StrokeSet& strokes, const SelectOptions& options, uint64_t transportKey) {
    const int m = env.faceRes();
    if (in.density.faceRes() != m || out.density.faceRes() != m)
        throw Error("select", "stroke transport is at edit resolution " +
                                  std::to_string(in.density.faceRes()) + " but the map is at " +
                                  std::to_string(m));
    if (!(options.meanAlbedo > 0) || !std::isfinite(options.meanAlbedo))
        throw Error("select",
                    "the scene's mean albedo must be positive (got " + num(options.meanAlbedo) + ")");
    if (!(options.epsScale >= 0) || !std::isfinite(options.epsScale))
        throw Error("select",
                    "the epsilon scale must be zero or positive (got " + num(options.epsScale) + ")");
    const float meanL = env.meanIntensity();
    if (!(meanL > 0)) throw Error("select", "the environment map is black: there is no light to select");

    auto ctx = std::make_shared<SelectionContext>();
    ctx->strokes = strokes;
    ctx->channels = options.channels;
    ctx->meanIntensity = meanL;
    ctx->meanAlbedo = options.meanAlbedo;
    ctx->epsScale = options.epsScale;
    ctx->epsilon = selectionEpsilon(env, options.meanAlbedo, options.epsScale);
    ctx->transportKey = transportKey;
    // The strokes' rendered means, exactly as the renderer computes them (rows at N).
    const CubeMap atN = mapAtLightResolution(env, in.lightFaceRes);
    ctx->renderedIn = renderWithRows(in.rows, atN);
    ctx->renderedOut = renderWithRows(out.rows, atN);
    ctx->kind = options.kind;
    if (ctx->kind == FeatureKind::Auto)  // not in the paper: the brighter stroke is the feature
        ctx->kind = luminance(ctx->renderedIn) >= luminance(ctx->renderedOut) ? FeatureKind::Highlight
                                                                              : FeatureKind::Shadow;

    Selection sel;
    sel.layers.foreground = CubeMap(m);
    sel.layers.background = CubeMap(m);
    sel.mask = CubeMap(m);
    sel.delta = CubeMap(m);
    const float eps = ctx->epsilon;
    const float sign = ctx->kind == FeatureKind::Highlight ? 1.0f : -1.0f;  // shadows: −Δ > ε
    const bool lum = options.channels == ChannelMode::Luminance;
    const CubeMap& tin = in.density;
    const CubeMap& tout = out.density;

    const Counts counts = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, env.texelCount(), 4096), Counts{},
        [&](const tbb::blocked_range<size_t>& r, Counts c) {
            for (size_t k = r.begin(); k != r.end(); ++k) {
                const Rgb l = env[k];
                const Rgb delta = l * tin[k] - l * tout[k];  // §3.1: Δ = L·t̄_in − L·t̄_out
                sel.delta[k] = delta;
                Rgb keep(0);
                if (lum) {
                    const float d = sign * luminance(delta);
                    c.largest = std::max(c.largest, d);
                    if (d > eps) keep = Rgb(1);
                } else {
                    for (int ch = 0; ch < 3; ++ch) {
                        const float d = sign * delta[ch];
                        c.largest = std::max(c.largest, d);
                        if (d > eps) keep[ch] = 1;
                    }
                }
                sel.mask[k] = keep;
                Rgb f(0);
                for (int ch = 0; ch < 3; ++ch)
                    if (keep[ch] > 0) {
                        f[ch] = l[ch];
                        ++c.channel[ch];
                    }
                if (keep.r + keep.g + keep.b > 0) ++c.any;
                sel.layers.foreground[k] = f;
                sel.layers.background[k] = l - f;  // exact: l − l = 0 or l − 0 = l
            }
            return c;
        },
        [](Counts a, const Counts& b) {
            for (int ch = 0; ch < 3; ++ch) a.channel[ch] += b.channel[ch];
            a.any += b.any;
            a.largest = std::max(a.largest, b.largest);
            return a;
        });

    if (counts.any == 0) {
        // §6 Limitations: "the interface returns empty selections if a designer places the
        // in and out strokes on the same feature or on two different features that are
        // generated by the same region of the environment map".
        const bool hl = ctx->kind == FeatureKind::Highlight;
        // What to try next: a lower ε if something came close to it, the other kind if
        // the difference has the other sign, otherwise only moving the out stroke helps.
        std::string hint;
        if (counts.largest > 0.05f * eps)
            hint = ", or lower the epsilon scale below " + num(options.epsScale * counts.largest / eps);
        else if (options.kind == FeatureKind::Auto)
            hint = "";
        else
            hint = hl ? ", or select a shadow (--kind shadow)" : ", or select a highlight (--kind highlight)";
        throw Error("select",
                    std::string("empty selection: no direction of the map has ") +
                        (hl ? "L·(t̄_in − t̄_out)" : "L·(t̄_out − t̄_in)") + " above ε = " + num(eps) +
                        " (the largest is " + num(counts.largest) + ", selecting a " + toString(ctx->kind) +
                        "). The in and out strokes are lit by the same region of the environment map: "
                        "put the out stroke on a nearby part of the image that lacks the feature" +
                        hint);
    }
    sel.selectedPerChannel = counts.channel;
    sel.selectedTexels = counts.any;
    ctx->in = std::move(in);
    ctx->out = std::move(out);
    sel.layers.context = std::move(ctx);
    if (options.fillIn) sel.layers = fillIn(sel.layers, sel.mask);
    return sel;
}

Selection selectFeature(const CubeMap& env, const TransportSource& transport, const StrokeSet& strokes,
                        const SelectOptions& options, ProgressFn progress, const Camera* camera) {
    const std::vector<uint32_t> inPixels =
        rasterizeGroup(strokes, "in", transport.width(), transport.height());
    const std::vector<uint32_t> outPixels =
        rasterizeGroup(strokes, "out", transport.width(), transport.height());
    // Rows of both strokes: one half of the progress each.
    auto half = [&](double offset) -> ProgressFn {
        if (!progress) return {};
        return [&progress, offset](double f) { return progress(offset + 0.5 * f); };
    };
    StrokeTransport tin =
        averageTransport(transport, inPixels, env.faceRes(), half(0.0), camera, groupWhere(strokes, "in"));
    StrokeTransport tout =
        averageTransport(transport, outPixels, env.faceRes(), half(0.5), camera, groupWhere(strokes, "out"));
    return selectFromTransport(env, std::move(tin), std::move(tout), strokes, options, transport.key());
}

CubeMap deltaView(const CubeMap& delta) {
    CubeMap out(delta.faceRes());
    for (size_t k = 0; k < delta.texelCount(); ++k) {
        const float d = luminance(delta[k]);
        out[k] = d > 0 ? Rgb(0, d, 0) : Rgb(-d, 0, 0);
    }
    return out;
}

}  // namespace envy
