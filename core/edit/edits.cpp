#include "core/edit/edits.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/edit/blur.h"
#include "core/edit/warp.h"
#include "core/util/error.h"

namespace envy {

namespace {

Layers withLayer(const Layers& layers, LayerTarget target, CubeMap edited) {
    Layers out = layers;
    out.layer(target) = std::move(edited);
    return out;
}

const char* channelName(int c) { return c == 0 ? "red" : c == 1 ? "green" : "blue"; }

}  // namespace

Layers adjustBrightness(const Layers& layers, const Rgb& alpha, LayerTarget target) {
    // §3.2: L̃f(ω) = α·Lf(ω).
    return withLayer(layers, target, layers.layer(target) * alpha);
}

ContrastFactors contrastFactors(const CubeMap& target, const CubeMap& other, const SelectionContext& context,
                                const Rgb& alpha) {
    if (context.out.rows.empty())
        throw Error("contrast", "needs the selection's out stroke (layers without a selection context)");
    const StrokeTransport& out = context.out;
    // ∫L t̄_out as rendered: the out stroke's mean colour under each layer.
    const Rgb scaled = renderWithRows(out.rows, mapAtLightResolution(target, out.lightFaceRes));
    const Rgb kept = renderWithRows(out.rows, mapAtLightResolution(other, out.lightFaceRes));

    ContrastFactors r;
    r.alpha = alpha;
    std::ostringstream note;
    for (int c = 0; c < 3; ++c) {
        const double a = alpha[c], f = scaled[c], b = kept[c];
        r.alphaBound[c] = f > 0 ? float(1.0 + b / f) : std::numeric_limits<float>::infinity();
        if (b > 0) {
            // §3.2: β = 1 + (1 − α)·∫Lf t̄_out / ∫Lb t̄_out.
            const double beta = 1.0 + (1.0 - a) * f / b;
            if (beta < 0) {
                r.clamped = true;
                note << (note.tellp() > 0 ? "; " : "") << channelName(c) << ": alpha " << a
                     << " is past the contrast bound " << r.alphaBound[c] << " (beta would be " << beta
                     << "), beta clamped to 0";
            }
            r.beta[c] = float(std::max(0.0, beta));
        } else if ((1.0 - a) * f != 0) {
            // The other layer does not light the out stroke: nothing can compensate.
            r.beta[c] = 1;
            note << (note.tellp() > 0 ? "; " : "") << channelName(c)
                 << ": the other layer does not light the out stroke, its mean cannot be kept";
        }
    }
    if (r.clamped)
        note << ". As in tonal adjustment there is a bound to how much contrast can be increased (§3.2); the "
                "out "
                "stroke's mean changes";
    r.note = note.str();
    return r;
}

ContrastResult adjustContrast(const Layers& layers, const Rgb& alpha, LayerTarget target) {
    if (!layers.context)
        throw Error("contrast", "needs the selection's out stroke (layers without a selection context)");
    const LayerTarget other =
        target == LayerTarget::Foreground ? LayerTarget::Background : LayerTarget::Foreground;
    ContrastResult r;
    static_cast<ContrastFactors&>(r) = contrastFactors(layers.layer(target), layers.layer(other), *layers.context, alpha);
    r.layers = layers;
    r.layers.layer(target) = layers.layer(target) * alpha;
    r.layers.layer(other) = layers.layer(other) * r.beta;
    return r;
}

Layers rotateLayer(const Layers& layers, const Mat3& r, LayerTarget target) {
    return withLayer(layers, target, rotateMap(layers.layer(target), r));
}

Layers blurLayer(const Layers& layers, double k, LayerTarget target, ProgressFn progress,
                 const BlurSettings& settings) {
    return withLayer(layers, target, blurMap(layers.layer(target), k, std::move(progress), settings));
}

Layers sharpenLayer(const Layers& layers, double s, std::optional<Vec3> centre, LayerTarget target) {
    return withLayer(layers, target, sharpenMap(layers.layer(target), s, centre));
}

}  // namespace envy
