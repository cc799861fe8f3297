#include "nodes/pixel_query.h"

#include "core/transport/render_exact.h"
#include "core/util/error.h"
#include "nodes/map_view.h"
#include "nodes/types/common.h"

namespace envy::nodes {

std::optional<PixelLighting> RenderPixelQuery::query(const GraphData& g, const std::string& render, int frame, int x,
                                                     int y, int count) {
    const Node* n = g.findNode(render);
    if (!n || n->type->id != "envy.Render") throw Error(nodeWhere(render), "is not a Render: no pixels to query");
    const Endpoint* scene = g.sourceOf({render, "scene"});
    const Endpoint* layers = g.sourceOf({render, "layers"});
    const Endpoint* light = layers ? layers : g.sourceOf({render, "envmap"});
    if (!scene || !light) return std::nullopt;
    if (!evaluator_.isCached(g, render, frame) || !evaluator_.isCached(g, scene->node, frame) ||
        !evaluator_.isCached(g, light->node, frame))
        return std::nullopt;
    auto sceneValue = valueAs<SceneValue>(evaluator_.evaluate(g, scene->node, scene->port, frame));
    if (!sceneValue) return std::nullopt;
    auto transport = sceneTransportIfOpen(*sceneValue);
    if (!transport || x < 0 || y < 0 || x >= transport->width() || y >= transport->height()) return std::nullopt;
    const uint64_t key = evaluator_.cacheKey(g, render, frame);
    std::lock_guard lock(mu_);
    if (key != lightKey_ || light_.faceRes() != transport->lightFaceRes()) {
        const int i = n->type->paramIndex("show");
        const auto show = std::get<std::string>(sampleParam(n->type->params[size_t(i)], n->params[size_t(i)], frame));
        const ImageLayer layer = layers ? parseImageLayer(show, nodeWhere(render)) : ImageLayer::Sum;
        auto map = viewedMap(evaluator_.evaluate(g, light->node, light->port, frame), layer, nodeWhere(render));
        light_ = lightForTransport(*map, transport->lightFaceRes());  // what the render multiplies (§4)
        lightKey_ = key;
    }
    return pixelLighting(*transport, light_, uint32_t(y) * uint32_t(transport->width()) + uint32_t(x), count);
}

}  // namespace envy::nodes
