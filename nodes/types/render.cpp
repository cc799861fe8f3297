// envy.Render: the real-time preview of §4 — the scene relit by the map through the
// wavelet-compressed transport (Ng et al. 2003), showing the sum or one layer (§3.1's
// foreground/background renders).
//
// Rendering is linear in the light, so the map — held as Σ c_i·B_i over the maps upstream
// nodes made (nodes/linear_map.h) — renders as Σ c_i·render(B_i). Each basis's render is
// made once, in one pass over the transport for all bases that lack one, and kept with the
// basis while this node's output holds it; a brightness or contrast change upstream then
// only re-composes images (§4's interactive rates without another transport multiply).
#include "core/prt/relight.h"
#include "core/util/hash.h"
#include "nodes/registry.h"
#include "nodes/types/common.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

void declare(NodeDeclBuilder& b) {
    b.category("Output").doc("Renders the scene lit by the map or the layers (PRT preview, §4).");
    b.input("scene", PortType::Scene);
    b.input("layers", PortType::Layers).makeOptional().describe("layers to render (or connect envmap)");
    b.input("envmap", PortType::EnvMap).makeOptional().describe("a map to render (or connect layers)");
    b.output("image", PortType::Image);
    b.addEnum("show", {"sum", "foreground", "background"}, "sum").describe("with layers: L = Lf + Lb, Lf or Lb");
    b.addInt("terms", 500, 6, 24576).describe("wavelet terms kept per pixel (§4: 500; 1000 for complex shadows)");
    b.addEnum("background", {"sharp", "light"}, "sharp")
        .describe("pixels that miss the scene: the map at its own resolution, or as the transport sees it (light resolution)");
}

/// The renders of \p bases not yet rendered for \p key, in one pass over the transport.
void renderMissing(const std::vector<const MapBasis*>& bases, uint64_t key, const CompressedTransport& transport,
                   const SharpBackground* background, EvalContext& ctx, std::vector<std::shared_ptr<const ImageRgb>>& parts) {
    std::vector<size_t> missing;
    for (size_t i = 0; i < bases.size(); ++i)
        if (!(parts[i] = bases[i]->findRender(key))) missing.push_back(i);
    if (missing.empty()) return;
    std::vector<WaveletLight> lights;
    lights.reserve(missing.size());
    for (size_t i : missing) lights.push_back(prepareLight(bases[i]->map(), transport.lightFaceRes()));
    std::vector<const WaveletLight*> lightPtrs;
    for (const WaveletLight& l : lights) lightPtrs.push_back(&l);
    std::vector<ImageRgb> images(missing.size());
    ctx.checkCancelled();
    relightInto(transport, lightPtrs, images);
    for (size_t m = 0; m < missing.size(); ++m) {
        const size_t i = missing[m];
        if (background) background->draw(images[m], bases[i]->map());
        parts[i] = std::make_shared<const ImageRgb>(std::move(images[m]));
        bases[i]->rememberRender(key, parts[i]);
    }
}

void evaluate(EvalContext& ctx) {
    const bool layers = ctx.isConnected("layers"), envmap = ctx.isConnected("envmap");
    if (layers == envmap) throw Error(layers ? "connect layers or envmap, not both" : "connect layers or envmap");
    auto scene = ctx.input<SceneValue>("scene");
    const std::string& show = ctx.getEnum("show");
    if (envmap && show != "sum") throw Error("show '" + show + "' needs layers; an envmap renders as 'sum'");
    CompressionSettings settings;
    settings.terms = ctx.getInt("terms");
    const bool sharp = ctx.getEnum("background") == "sharp";

    // The light first: a scene evaluated for the first time then precomputes its transport
    // with a light to preview it by (the Select's input map, or this envmap), coarse to fine.
    std::shared_ptr<const LinearMap> light;
    ImageLayer which = ImageLayer::Sum;
    if (envmap) {
        light = ctx.input<EnvMapValue>("envmap")->linear();
    } else {
        auto in = ctx.input<LayersValue>("layers");
        which = show == "foreground" ? ImageLayer::Foreground : show == "background" ? ImageLayer::Background : ImageLayer::Sum;
        light = which == ImageLayer::Foreground   ? in->foregroundLinear()
                : which == ImageLayer::Background ? in->backgroundLinear()
                                                  : LinearMap::sum(*in->foregroundLinear(), *in->backgroundLinear());
    }
    auto transport = sceneCompressedTransport(*scene, settings, ctx, &light->map());
    // A basis's render depends on the transport, its compression and the background mode.
    const uint64_t key = Hasher().str("envy.Render").pod(transport->sourceKey()).pod(settings.hash()).pod(sharp).digest();
    std::vector<const MapBasis*> bases;
    for (const LinearMap::Term& t : light->terms()) bases.push_back(t.basis.get());
    auto background = sharp ? sceneBackground(*scene, light->faceRes(), ctx) : nullptr;
    ctx.checkCancelled();
    // Maps met for the first time, several at once (an edit upstream of a split made new
    // layers): render their sum, one light. Per-map renders pay off only when the same maps
    // come back with other weights, so they are made then — the next Brightness or
    // Contrast change — and re-composed from there on.
    bool firstMeeting = bases.size() > 1;
    for (const MapBasis* b : bases) firstMeeting = !b->seenBy(key) && firstMeeting;
    if (firstMeeting) {
        ImageRgb image = relight(*transport, prepareLight(light->map(), transport->lightFaceRes()));
        if (background) background->draw(image, light->map());
        ctx.setOutput("image", std::make_shared<ImageValue>(std::move(image), which));
        return;
    }
    std::vector<std::shared_ptr<const ImageRgb>> parts(bases.size());
    renderMissing(bases, key, *transport, background.get(), ctx, parts);
    std::vector<const ImageRgb*> images;
    std::vector<Rgb> weights;
    for (size_t i = 0; i < parts.size(); ++i) {
        images.push_back(parts[i].get());
        weights.push_back(light->terms()[i].weight);
    }
    ImageRgb image = composeImages(images, weights);
    ctx.setOutput("image", std::make_shared<ImageValue>(std::move(image), which, std::move(parts)));
}

}  // namespace

void registerRender(NodeRegistry& reg) { reg.add("envy.Render", "Render", declare, evaluate); }

}  // namespace envy::nodes
