// envy.Select: §3.1. In and out strokes on the rendered image split the map into the
// foreground that makes the marked feature and the background, L = Lf + Lb exactly, reading
// the exact transport of the stroked pixels (§4 "Selection").
#include "core/edit/selection.h"
#include "core/edit/strokes.h"
#include "core/scene/scene.h"
#include "nodes/registry.h"
#include "nodes/types/common.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Layers").doc("Splits the map into the layer that makes a sketched lighting feature and the rest (§3.1).");
    b.input("envmap", PortType::EnvMap).describe("the map to split, at the edit resolution");
    addStrokeSceneInput(b);
    b.output("layers", PortType::Layers);
    b.output("delta", PortType::EnvMap).describe("Δ as in the paper's Fig. 2: green where positive, red where negative");
    b.addStrokes("strokes").describe("{\"in\": [...], \"out\": [...]}: strokes in image pixels (core/edit/strokes.h)").checkJson =
        checkStrokesJson;
    addStrokeFrameParam(b);
    b.addEnum("kind", {"auto", "highlight", "shadow"}, "auto")
        .describe("highlight (or diffuse gradient): Δ > ε; shadow: −Δ > ε; auto: by which stroke renders brighter");
    b.addEnum("channels", {"rgb", "luminance"}, "rgb").describe("a mask per channel (the paper) or one from luminance");
    b.addFloat("eps_scale", 1.0, 0.0, 1000.0).describe("s in ε = s·0.2·L̄·ρ̄");
}

void evaluate(EvalContext& ctx) {
    auto env = ctx.input<EnvMapValue>("envmap");
    auto scene = strokeScene(ctx);
    SelectOptions opts;
    opts.kind = parseFeatureKind(ctx.getEnum("kind"), "kind");
    opts.channels = parseChannelMode(ctx.getEnum("channels"), "channels");
    opts.epsScale = float(ctx.getFloat("eps_scale"));
    opts.meanAlbedo = scene->scene().meanAlbedo();
    const StrokeSet strokes = strokesParam(ctx, "strokes");
    auto transport = sceneTransport(*scene, ctx, &env->map());  // the partial preview is lit by the input map
    // selectFeature() split in two so the averaged rows of unchanged strokes are reused.
    const int res = env->map().faceRes();
    auto in = strokeTransport(*scene, *transport, strokes, "in", res, ctx);
    auto out = strokeTransport(*scene, *transport, strokes, "out", res, ctx);
    Selection sel = selectFromTransport(env->map(), *in, *out, strokes, opts, transport->key());
    ctx.setOutput("delta", std::make_shared<EnvMapValue>(deltaView(sel.delta)));
    auto layers = LayersValue::make(std::move(sel.layers), std::make_shared<const CubeMap>(std::move(sel.mask)));
    ctx.setOutput("layers", layers->holding({std::move(in), std::move(out)}));
}

}  // namespace

void registerSelect(NodeRegistry& reg) { reg.add("envy.Select", "Select", declare, evaluate); }

}  // namespace envy::nodes
