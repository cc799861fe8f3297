// envy.TranslateHighlight and envy.TranslateShadow: §3.2 "Translation" driven by a reference
// stroke (where the feature is) and a target stroke (where it should go): the layer is
// rotated by the minimal rotation taking ω_r to ω_t. "amount" slerps from no rotation to the
// whole one, so the move can be keyframed (§3.3: rotations are interpolated).
#include <cmath>
#include <optional>

#include "core/edit/strokes.h"
#include "core/edit/translate.h"
#include "core/edit/warp.h"
#include "nodes/registry.h"
#include "nodes/types/common.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declareCommon(NodeDeclBuilder& b) {
    b.input("layers", PortType::Layers);
    addStrokeSceneInput(b);
    b.output("layers", PortType::Layers);
    b.addStrokes("strokes").describe("{\"reference\": [...], \"target\": [...]}: strokes in image pixels").checkJson = checkStrokesJson;
    addStrokeFrameParam(b);
    b.addFloat("amount", 1.0, 0.0, 1.0).describe("fraction of the rotation applied (slerp from none to all)");
    addLayerParam(b, "the layer moved");
}

void declareHighlight(NodeDeclBuilder& b) {
    b.category("Edit").doc("Moves a highlight from the reference stroke to the target stroke (§3.2).");
    declareCommon(b);
}

void declareShadow(NodeDeclBuilder& b) {
    b.category("Edit").doc("Moves a shadow from the reference stroke to the target stroke, pivoting about its occluder (§3.2).");
    declareCommon(b);
}

/// What the map view draws for \p r at rotation \p applied (nodes/map_view.h).
TranslationMarks marksOf(const TranslationResult& r, const glm::mat3& applied) {
    TranslationMarks m;
    m.reference = r.from;
    m.target = r.to;
    m.applied = glm::normalize(applied * r.from);
    return m;
}

/// The result of a translation at the "amount" asked, keeping \p held (the strokes' averaged
/// transports, which later evaluations reuse while this result holds them), with the marks
/// the map view draws; \p pivotDirection is set for shadows.
void output(EvalContext& ctx, const LayersValue& in, TranslationResult r,
            std::vector<std::shared_ptr<const StrokeTransport>> held = {}, std::optional<Vec3> pivotDirection = {}) {
    const double amount = ctx.getFloat("amount");
    std::shared_ptr<const LayersValue> out;
    TranslationMarks marks;
    if (amount >= 1.0) {
        marks = marksOf(r, r.rotation);
        out = LayersValue::make(std::move(r.layers), in.selectionMask())->markedEdited();
    } else {
        const glm::quat q = glm::slerp(glm::quat(1, 0, 0, 0), glm::normalize(glm::quat_cast(r.rotation)), float(amount));
        const LayerTarget target = layerParam(ctx);
        marks = marksOf(r, glm::mat3_cast(q));
        auto turned = std::make_shared<const CubeMap>(rotateMap(in.linear(target)->map(), glm::mat3_cast(q)));
        out = in.withLayer(target, turned);
    }
    if (pivotDirection) {
        marks.hasPivot = true;
        marks.pivotDirection = *pivotDirection;
    }
    if (!held.empty()) out = out->holding(std::move(held));
    ctx.setOutput("layers", out->withTranslationMarks(marks));
}

/// The direction from the mean scene point of the reference stroke to the shadow's pivot
/// (§3.2: the pivot lies between the reference and the light), or nothing if degenerate.
std::optional<Vec3> pivotDirectionOf(const TransportSource& transport, const StrokeSet& strokes, const Vec3& pivot) {
    DVec3 sum(0);
    size_t n = 0;
    for (uint32_t p : rasterizeGroup(strokes, "reference", transport.width(), transport.height()))
        if (const PixelSample& s = transport.pixel(p); s.hit) {
            sum += DVec3(s.position);
            ++n;
        }
    if (n == 0) return std::nullopt;
    const Vec3 d = pivot - Vec3(sum / double(n));
    if (!(glm::length(d) > 0)) return std::nullopt;
    return glm::normalize(d);
}

void evaluateHighlight(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    auto scene = strokeScene(ctx);
    const StrokeSet strokes = strokesParam(ctx, "strokes");
    auto transport = sceneTransport(*scene, ctx);
    // The strokes' averaged rows are kept (strokeTransport), so a change upstream or to one
    // stroke reads only what is new.
    const LayerTarget layer = layerParam(ctx);
    const int m = (layer == LayerTarget::Foreground ? in->foreground() : in->background()).faceRes();
    auto ref = strokeTransport(*scene, *transport, strokes, "reference", m, ctx);
    auto tgt = strokeTransport(*scene, *transport, strokes, "target", m, ctx);
    TranslationResult r = translateHighlight(in->toLayers(), *ref, *tgt, layer);
    output(ctx, *in, std::move(r), {std::move(ref), std::move(tgt)});
}

void evaluateShadow(EvalContext& ctx) {
    auto in = ctx.input<LayersValue>("layers");
    auto scene = strokeScene(ctx);
    const StrokeSet strokes = strokesParam(ctx, "strokes");
    auto transport = sceneTransport(*scene, ctx);
    auto tracer = sceneTracer(*scene);
    TranslationResult r = translateShadow(in->toLayers(), *transport, *tracer, strokes, layerParam(ctx));
    // Pixels that see the map have no scene point to shadow: they are left out, and said so.
    auto note = [](size_t missed, size_t all, const char* group) {
        return std::to_string(missed) + " of " + std::to_string(all) + " pixels of the " + group +
               " strokes see only the environment map and were left out";
    };
    if (r.referenceMissed) ctx.warn(note(r.referenceMissed, r.referencePixels, "reference"));
    if (r.targetMissed) ctx.warn(note(r.targetMissed, r.targetPixels, "target"));
    const std::optional<Vec3> pivot = pivotDirectionOf(*transport, strokes, r.pivot);
    output(ctx, *in, std::move(r), {}, pivot);
}

}  // namespace

void registerTranslateHighlight(NodeRegistry& reg) {
    reg.add("envy.TranslateHighlight", "Translate Highlight", declareHighlight, evaluateHighlight);
}
void registerTranslateShadow(NodeRegistry& reg) {
    reg.add("envy.TranslateShadow", "Translate Shadow", declareShadow, evaluateShadow);
}

}  // namespace envy::nodes
