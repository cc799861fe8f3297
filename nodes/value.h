#pragma once
/// \file The immutable values that travel on the edges of a graph.
///
/// Every value is held as std::shared_ptr<const T> and never changes once made, so the
/// evaluator can hand one result to many consumers and threads, and the cache can keep it
/// without copying. Each value carries a PortType tag so that ports type-check when they are
/// connected and a consumer can downcast safely.
#include <cstddef>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "core/edit/layers.h"
#include "core/envmap/cubemap.h"
#include "core/image/image.h"
#include "nodes/linear_map.h"

namespace envy {
struct Scene;
}

namespace envy::nodes {

class SharedResources;

/// What a port carries. Two ports connect only if their types are equal.
enum class PortType : uint8_t {
    EnvMap,  ///< an environment map (EnvMapValue)
    Layers,  ///< a foreground/background split L = Lf + Lb with its selection (LayersValue)
    Image,   ///< a rendered image and the layer it shows (ImageValue)
    Scene,   ///< a scene at one frame with its shared transport (SceneValue)
};

/// "EnvMap", "Layers", "Image", "Scene": the names used in files and messages.
std::string_view portTypeName(PortType t);

/// Base of every edge value.
class Value {
public:
    virtual ~Value() = default;
    virtual PortType type() const = 0;
    /// Bytes this value keeps alive, for the cache budget. Storage shared with other values
    /// (a layer passed through unchanged) is counted by each, so the sum is an upper bound.
    virtual size_t sizeBytes() const = 0;
};

using ValuePtr = std::shared_ptr<const Value>;

/// Bytes held by a cube map's texels.
size_t cubeMapBytes(const CubeMap& m);

/// An environment map, held as a weighted sum of shared maps (LinearMap) so that edits
/// which only rescale layers, and the renders of them, need no texel arithmetic.
class EnvMapValue final : public Value {
public:
    explicit EnvMapValue(std::shared_ptr<const LinearMap> map);
    explicit EnvMapValue(std::shared_ptr<const CubeMap> map) : EnvMapValue(LinearMap::of(std::move(map))) {}
    explicit EnvMapValue(CubeMap map) : EnvMapValue(LinearMap::of(std::move(map))) {}
    static constexpr PortType kType = PortType::EnvMap;
    PortType type() const override { return kType; }
    size_t sizeBytes() const override;

    /// The map's texels (summed on first use).
    const CubeMap& map() const { return map_->map(); }
    const std::shared_ptr<const CubeMap>& mapPtr() const { return map_->mapPtr(); }
    /// The map as weights over basis maps.
    const std::shared_ptr<const LinearMap>& linear() const { return map_; }

private:
    std::shared_ptr<const LinearMap> map_;
};

/// What a translation node found (§3.2), drawn by the map view: ω_r → ω_t and, for
/// shadows, the direction from the reference stroke's points to the pivot.
struct TranslationMarks {
    Vec3 reference{0};        ///< ω_r
    Vec3 target{0};           ///< ω_t
    Vec3 applied{0};          ///< where ω_r went at the node's "amount" (ω_t at 1)
    bool hasPivot = false;    ///< shadows only
    Vec3 pivotDirection{0};   ///< unit: from the mean reference point towards the pivot
};

/// A split of an environment map into foreground and background layers (§3.1: L = Lf + Lb),
/// with what the selection that made it knew (its strokes and averaged transports, which
/// Contrast reads) and its mask (which FillIn reads). Layers are shared, so an edit that
/// changes one layer passes the other through without a copy.
class LayersValue final : public Value {
public:
    /// \p fg and \p bg must have the same face resolution; \p context and \p mask may be
    /// null (layers read from files; layers swapped, whose background holes the mask no longer
    /// describes).
    LayersValue(std::shared_ptr<const CubeMap> fg, std::shared_ptr<const CubeMap> bg,
                std::shared_ptr<const SelectionContext> context = nullptr, std::shared_ptr<const CubeMap> mask = nullptr);
    /// The same from layers held as weighted sums (LinearMap).
    LayersValue(std::shared_ptr<const LinearMap> fg, std::shared_ptr<const LinearMap> bg,
                std::shared_ptr<const SelectionContext> context, std::shared_ptr<const CubeMap> mask);
    /// Takes core/edit's Layers (moving its maps), keeping \p mask.
    static std::shared_ptr<const LayersValue> make(Layers&& layers, std::shared_ptr<const CubeMap> mask);
    static constexpr PortType kType = PortType::Layers;
    PortType type() const override { return kType; }
    size_t sizeBytes() const override;

    /// The layers' texels (each summed on first use).
    const CubeMap& foreground() const { return fg_->map(); }
    const CubeMap& background() const { return bg_->map(); }
    const std::shared_ptr<const CubeMap>& foregroundPtr() const { return fg_->mapPtr(); }
    const std::shared_ptr<const CubeMap>& backgroundPtr() const { return bg_->mapPtr(); }
    /// The layers as weights over basis maps.
    const std::shared_ptr<const LinearMap>& foregroundLinear() const { return fg_; }
    const std::shared_ptr<const LinearMap>& backgroundLinear() const { return bg_; }
    const std::shared_ptr<const LinearMap>& linear(LayerTarget t) const { return t == LayerTarget::Foreground ? fg_ : bg_; }
    /// These layers with layer \p t replaced by \p edited; the other layer (shared, not
    /// copied), the context and the mask are kept, and the result is marked edited().
    std::shared_ptr<const LayersValue> withLayer(LayerTarget t, std::shared_ptr<const LinearMap> edited) const;
    std::shared_ptr<const LayersValue> withLayer(LayerTarget t, std::shared_ptr<const CubeMap> edited) const;
    const std::shared_ptr<const SelectionContext>& context() const { return context_; }
    /// True when an edit (withLayer(), markedEdited()) made these layers from a split, so that
    /// Lf + Lb is no longer the map the selection split: what FillIn refuses (see fill_in.cpp).
    /// Select, ReadLayers and FillIn make unedited layers.
    bool edited() const { return edited_; }
    /// These layers, marked edited() (for an edit that builds its result anew).
    std::shared_ptr<const LayersValue> markedEdited() const;
    /// Per channel, 1 where the selection moved a texel to the foreground; null if unknown.
    const std::shared_ptr<const CubeMap>& selectionMask() const { return mask_; }
    /// core/edit's Layers (a copy of both maps), for the edit operations.
    Layers toLayers() const;
    /// These layers, also keeping \p held alive (and counted) while they are: what the node
    /// that made them memoized in the evaluator's weak store (a Select's averaged stroke
    /// transports, which the next selection with the same strokes reuses).
    std::shared_ptr<const LayersValue> holding(std::vector<std::shared_ptr<const StrokeTransport>> held) const;
    /// These layers with what the translation that made them found. Only the node that
    /// translated sets it: withLayer() (every edit downstream) drops it.
    std::shared_ptr<const LayersValue> withTranslationMarks(const TranslationMarks& marks) const;
    const std::optional<TranslationMarks>& translationMarks() const { return marks_; }

private:
    std::shared_ptr<const LinearMap> fg_, bg_;
    std::shared_ptr<const SelectionContext> context_;
    std::shared_ptr<const CubeMap> mask_;
    std::vector<std::shared_ptr<const StrokeTransport>> held_;
    bool edited_ = false;
    std::optional<TranslationMarks> marks_;
};

/// Which part of the lighting an image shows (the paper's previews of Lf, Lb and L).
enum class ImageLayer : uint8_t { Sum, Foreground, Background };

/// A rendered image.
class ImageValue final : public Value {
public:
    ImageValue(ImageRgb image, ImageLayer layer) : image_(std::move(image)), layer_(layer) {}
    /// An image composed from \p parts (renders of basis maps, LinearMap), which it keeps
    /// alive — and counts — so that a later render can re-compose them.
    ImageValue(ImageRgb image, ImageLayer layer, std::vector<std::shared_ptr<const ImageRgb>> parts)
        : image_(std::move(image)), layer_(layer), parts_(std::move(parts)) {}
    static constexpr PortType kType = PortType::Image;
    PortType type() const override { return kType; }
    size_t sizeBytes() const override;

    const ImageRgb& image() const { return image_; }
    ImageLayer layer() const { return layer_; }
    /// The renders this image was composed from (empty if it was not composed).
    const std::vector<std::shared_ptr<const ImageRgb>>& parts() const { return parts_; }

private:
    ImageRgb image_;
    ImageLayer layer_;
    std::vector<std::shared_ptr<const ImageRgb>> parts_;
};

/// A scene. Its heavy companions — the transport matrix (precomputed once per
/// scene and kept on disk, core/transport), the ray tracer, the compressed transports — are
/// made on first use by the nodes that need them and kept in resources(), which every Scene
/// value of the same scene content shares (the evaluator hands it out by content
/// hash), so one transport serves every node downstream.
class SceneValue final : public Value {
public:
    /// \p contentHash is Scene::contentHash(); \p resources is the scene's shared store;
    /// \p cacheDir the folder for transport caches ("" = the default).
    SceneValue(std::shared_ptr<const Scene> scene, uint64_t contentHash, std::shared_ptr<const SharedResources> resources,
               std::string cacheDir);
    static constexpr PortType kType = PortType::Scene;
    PortType type() const override { return kType; }
    /// The scene's own arrays; the transport lives on disk and its row cache is bounded
    /// (TransportCache::setRowCacheBytes), so it is not counted.
    size_t sizeBytes() const override;

    const Scene& scene() const { return *scene_; }
    const std::shared_ptr<const Scene>& scenePtr() const { return scene_; }
    uint64_t contentHash() const { return hash_; }
    const SharedResources& resources() const { return *resources_; }
    const std::string& cacheDir() const { return cacheDir_; }

private:
    std::shared_ptr<const Scene> scene_;
    uint64_t hash_;
    std::shared_ptr<const SharedResources> resources_;
    std::string cacheDir_;
};

/// \p v as a T (T::kType must match v->type()); nullptr if \p v is null or of another type.
template <class T>
std::shared_ptr<const T> valueAs(const ValuePtr& v) {
    if (!v || v->type() != T::kType) return nullptr;
    return std::static_pointer_cast<const T>(v);
}

}  // namespace envy::nodes
