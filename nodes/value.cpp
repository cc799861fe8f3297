#include "nodes/value.h"

#include "core/scene/scene.h"
#include "core/util/error.h"
#include "nodes/resources.h"

namespace envy::nodes {

std::string_view portTypeName(PortType t) {
    switch (t) {
        case PortType::EnvMap: return "EnvMap";
        case PortType::Layers: return "Layers";
        case PortType::Image: return "Image";
        case PortType::Scene: return "Scene";
    }
    return "?";
}

size_t cubeMapBytes(const CubeMap& m) { return sizeof(CubeMap) + m.texelCount() * sizeof(Rgb); }

EnvMapValue::EnvMapValue(std::shared_ptr<const LinearMap> map) : map_(std::move(map)) {
    if (!map_ || map_->terms().empty()) throw Error("an EnvMap value needs a map");
}

size_t EnvMapValue::sizeBytes() const { return sizeof(*this) + map_->sizeBytes(); }

namespace {
std::shared_ptr<const LinearMap> linearOf(std::shared_ptr<const CubeMap> map) {
    return map ? LinearMap::of(std::move(map)) : nullptr;
}
}  // namespace

LayersValue::LayersValue(std::shared_ptr<const CubeMap> fg, std::shared_ptr<const CubeMap> bg,
                         std::shared_ptr<const SelectionContext> context, std::shared_ptr<const CubeMap> mask)
    : LayersValue(linearOf(std::move(fg)), linearOf(std::move(bg)), std::move(context), std::move(mask)) {}

LayersValue::LayersValue(std::shared_ptr<const LinearMap> fg, std::shared_ptr<const LinearMap> bg,
                         std::shared_ptr<const SelectionContext> context, std::shared_ptr<const CubeMap> mask)
    : fg_(std::move(fg)), bg_(std::move(bg)), context_(std::move(context)), mask_(std::move(mask)) {
    if (!fg_ || !bg_ || fg_->terms().empty() || bg_->terms().empty()) throw Error("a Layers value needs both layers");
    if (fg_->faceRes() != bg_->faceRes())
        throw Error("foreground (" + std::to_string(fg_->faceRes()) + "²) and background (" +
                    std::to_string(bg_->faceRes()) + "²) layers differ in face resolution");
    if (mask_ && mask_->faceRes() != fg_->faceRes()) mask_.reset();
}

std::shared_ptr<const LayersValue> LayersValue::make(Layers&& layers, std::shared_ptr<const CubeMap> mask) {
    return std::make_shared<const LayersValue>(std::make_shared<const CubeMap>(std::move(layers.foreground)),
                                               std::make_shared<const CubeMap>(std::move(layers.background)),
                                               std::move(layers.context), std::move(mask));
}

std::shared_ptr<const LayersValue> LayersValue::withLayer(LayerTarget t, std::shared_ptr<const LinearMap> edited) const {
    const bool fg = t == LayerTarget::Foreground;
    auto out = std::make_shared<LayersValue>(fg ? std::move(edited) : fg_, fg ? bg_ : std::move(edited), context_, mask_);
    out->edited_ = true;
    return out;
}

std::shared_ptr<const LayersValue> LayersValue::markedEdited() const {
    auto out = std::make_shared<LayersValue>(*this);
    out->edited_ = true;
    return out;
}

std::shared_ptr<const LayersValue> LayersValue::withLayer(LayerTarget t, std::shared_ptr<const CubeMap> edited) const {
    return withLayer(t, LinearMap::of(std::move(edited)));
}

std::shared_ptr<const LayersValue> LayersValue::holding(std::vector<std::shared_ptr<const StrokeTransport>> held) const {
    auto out = std::make_shared<LayersValue>(*this);
    out->held_ = std::move(held);
    return out;
}

std::shared_ptr<const LayersValue> LayersValue::withTranslationMarks(const TranslationMarks& marks) const {
    auto out = std::make_shared<LayersValue>(*this);
    out->marks_ = marks;
    return out;
}

Layers LayersValue::toLayers() const { return Layers{foreground(), background(), context_}; }

namespace {
size_t strokeTransportBytes(const StrokeTransport& t) {
    return sizeof(t) + t.pixels.size() * sizeof(uint32_t) + t.rows.size() * sizeof(Rgb) + cubeMapBytes(t.density);
}
size_t contextBytes(const SelectionContext& c) { return sizeof(c) + strokeTransportBytes(c.in) + strokeTransportBytes(c.out); }
}  // namespace

size_t LayersValue::sizeBytes() const {
    size_t n = sizeof(*this) + fg_->sizeBytes();
    if (bg_ != fg_) n += bg_->sizeBytes();
    if (mask_) n += cubeMapBytes(*mask_);
    if (context_) n += contextBytes(*context_);
    for (const auto& t : held_) n += strokeTransportBytes(*t);
    return n;
}

size_t ImageValue::sizeBytes() const {
    size_t n = sizeof(*this) + image_.pixels.size() * sizeof(Rgb);
    for (const auto& p : parts_) n += sizeof(*p) + p->pixels.size() * sizeof(Rgb);
    return n;
}

SceneValue::SceneValue(std::shared_ptr<const Scene> scene, uint64_t contentHash,
                       std::shared_ptr<const SharedResources> resources, std::string cacheDir)
    : scene_(std::move(scene)), hash_(contentHash), resources_(std::move(resources)),
      cacheDir_(std::move(cacheDir)) {
    if (!scene_ || !resources_) throw Error("a Scene value needs a scene and its resources");
}

size_t SceneValue::sizeBytes() const {
    const Scene& s = *scene_;
    size_t n = sizeof(*this) + sizeof(Scene) + s.positions.size() * sizeof(Vec3) + s.normals.size() * sizeof(Vec3) +
               s.triangles.size() * sizeof(glm::uvec3) + s.triangleMaterial.size() * sizeof(uint32_t) +
               s.materials.size() * sizeof(Material) + s.objects.size() * sizeof(SceneObject);
    return n;
}

}  // namespace envy::nodes
