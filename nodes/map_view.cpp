#include "nodes/map_view.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include <tbb/parallel_for.h>

#include "core/util/error.h"

namespace envy::nodes {

ImageLayer parseImageLayer(const std::string& s, const std::string& where) {
    if (s == "sum") return ImageLayer::Sum;
    if (s == "fg" || s == "foreground") return ImageLayer::Foreground;
    if (s == "bg" || s == "background") return ImageLayer::Background;
    throw Error(where, "unknown layer '" + s + "' (choose fg, bg or sum)");
}

const char* toString(ImageLayer layer) {
    switch (layer) {
        case ImageLayer::Foreground: return "foreground";
        case ImageLayer::Background: return "background";
        case ImageLayer::Sum: break;
    }
    return "sum";
}

std::shared_ptr<const CubeMap> viewedMap(const ValuePtr& v, ImageLayer layer, const std::string& where) {
    if (!v) throw Error(where, "nothing to draw as a map");
    if (auto env = valueAs<EnvMapValue>(v)) return env->mapPtr();
    if (auto layers = valueAs<LayersValue>(v)) {
        if (layer == ImageLayer::Foreground) return layers->foregroundPtr();
        if (layer == ImageLayer::Background) return layers->backgroundPtr();
        return LinearMap::sum(*layers->foregroundLinear(), *layers->backgroundLinear())->mapPtr();
    }
    throw Error(where, "an " + std::string(portTypeName(v->type())) +
                           " output has no environment map to draw (view an EnvMap or Layers output, or the Render's input)");
}

namespace {

/// For each pixel, the texel of a map of \p faceRes at its centre (or −1 where the image
/// shows no direction). The same for every map of that resolution (mask, Δ), and for every
/// redraw while the user edits: the last table is kept.
std::shared_ptr<const std::vector<int64_t>> texelOfPixels(const MapLayout& layout, int faceRes) {
    static std::mutex mu;
    static MapLayout lastLayout{MapProjection::LatLong, 0};
    static int lastRes = 0;
    static std::shared_ptr<const std::vector<int64_t>> last;
    {
        std::lock_guard lock(mu);
        if (last && lastRes == faceRes && lastLayout.size == layout.size && lastLayout.projection == layout.projection)
            return last;
    }
    const int w = layout.width(), h = layout.height();
    const CubeMap probe(faceRes);  // texelIndexOf needs only the resolution
    auto out = std::make_shared<std::vector<int64_t>>(size_t(w) * size_t(h), -1);
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x)
            if (auto d = layout.direction(Vec2(float(x) + 0.5f, float(y) + 0.5f)))
                (*out)[size_t(y) * size_t(w) + size_t(x)] = int64_t(probe.texelIndexOf(*d));
    });
    std::lock_guard lock(mu);
    lastLayout = layout;
    lastRes = faceRes;
    last = out;
    return out;
}

std::vector<uint8_t> outlineOf(const MapLayout& layout, const CubeMap& mask, const std::vector<int64_t>& texel);
void paintDeltaOf(const MapLayout& layout, const CubeMap& delta, const std::vector<int64_t>& texel, std::vector<uint8_t>& rgba);

void put(std::vector<uint8_t>& rgba, size_t pixel, uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
    uint8_t* p = &rgba[pixel * 4];
    p[0] = r;
    p[1] = g;
    p[2] = b;
    p[3] = a;
}

MapMarker marker(const MapLayout& layout, MapMarker::Kind kind, const Vec3& dir, std::string label) {
    MapMarker m;
    m.kind = kind;
    m.direction = glm::normalize(dir);
    m.position = layout.position(dir).value_or(Vec2(0));
    m.label = std::move(label);
    return m;
}

}  // namespace

std::vector<uint8_t> maskOutline(const MapLayout& layout, const CubeMap& mask) {
    return outlineOf(layout, mask, *texelOfPixels(layout, mask.faceRes()));
}

void paintDelta(const MapLayout& layout, const CubeMap& delta, std::vector<uint8_t>& rgba) {
    paintDeltaOf(layout, delta, *texelOfPixels(layout, delta.faceRes()), rgba);
}

namespace {

std::vector<uint8_t> outlineOf(const MapLayout& layout, const CubeMap& mask, const std::vector<int64_t>& texel) {
    const int w = layout.width(), h = layout.height();
    // -1: no direction; 0: outside the mask; 1: inside.
    std::vector<int8_t> inside(texel.size(), -1);
    for (size_t i = 0; i < texel.size(); ++i)
        if (texel[i] >= 0) inside[i] = mask[size_t(texel[i])] != Rgb(0) ? 1 : 0;
    const bool wrap = layout.projection == MapProjection::LatLong;
    auto at = [&](int x, int y) -> int8_t {
        if (y < 0 || y >= h) return -1;
        if (x < 0 || x >= w) {
            if (!wrap) return -1;
            x = (x + w) % w;
        }
        return inside[size_t(y) * size_t(w) + size_t(x)];
    };
    std::vector<uint8_t> out(texel.size(), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (at(x, y) == 1 && (at(x - 1, y) == 0 || at(x + 1, y) == 0 || at(x, y - 1) == 0 || at(x, y + 1) == 0))
                out[size_t(y) * size_t(w) + size_t(x)] = 1;
    return out;
}

void paintDeltaOf(const MapLayout& layout, const CubeMap& delta, const std::vector<int64_t>& texel, std::vector<uint8_t>& rgba) {
    float largest = 0;
    for (const Rgb& c : delta.texels()) largest = std::max({largest, std::abs(c.g), std::abs(c.r)});
    if (!(largest > 0)) return;
    for (size_t i = 0; i < texel.size(); ++i) {
        if (texel[i] < 0) continue;
        const Rgb& c = delta[size_t(texel[i])];
        const float signedValue = c.g - c.r;  // deltaView: green holds Δ > 0, red −Δ
        if (signedValue == 0) continue;
        const float a = std::sqrt(std::min(1.0f, std::abs(signedValue) / largest));
        const uint8_t alpha = uint8_t(std::lround(16 + 214 * a));  // faint where Δ is small, the map shows through
        if (signedValue > 0) put(rgba, i, 40, 230, 60, alpha);
        else put(rgba, i, 240, 50, 50, alpha);
    }
}

}  // namespace

std::vector<std::vector<Vec2>> greatCirclePath(const MapLayout& layout, const Vec3& a, const Vec3& b, int steps) {
    std::vector<std::vector<Vec2>> out;
    const Vec3 u = glm::normalize(a), v = glm::normalize(b);
    const float angle = std::acos(std::clamp(glm::dot(u, v), -1.0f, 1.0f));
    // A jump longer than a quarter of the image between neighbouring samples is a seam.
    const float jump = 0.25f * float(layout.width());
    std::optional<Vec2> last;
    bool lastTop = u.y >= 0;
    steps = std::max(1, steps);
    for (int i = 0; i <= steps; ++i) {
        const float t = float(i) / float(steps);
        Vec3 d = u;
        if (angle > 1e-6f) d = (std::sin((1 - t) * angle) * u + std::sin(t * angle) * v) / std::sin(angle);
        const auto p = layout.position(d);
        if (!p) continue;
        const bool top = d.y >= 0;
        const bool split = !last || glm::length(*p - *last) > jump ||
                           (layout.projection == MapProjection::Hemispheres && top != lastTop);
        if (split) out.emplace_back();
        out.back().push_back(*p);
        last = p;
        lastTop = top;
    }
    return out;
}

MapView makeMapView(const MapViewInputs& in, const MapLayout& layout, const MapOverlayToggles& show) {
    MapView v;
    v.layout = layout;
    v.map = viewedMap(in.value, in.layer, "map view");
    v.image = projectMap(*v.map, layout);
    v.overlay.assign(size_t(layout.width()) * size_t(layout.height()) * 4, 0);
    std::vector<std::string> notes;
    auto layers = valueAs<LayersValue>(in.value);
    auto texelsFor = [&](int faceRes) { return texelOfPixels(layout, faceRes); };
    if (show.delta) {
        if (in.delta) paintDeltaOf(layout, *in.delta, *texelsFor(in.delta->faceRes()), v.overlay);
        else notes.push_back("no Select upstream: no Δ");
    }
    if (show.outline) {
        if (layers && layers->selectionMask()) {
            const CubeMap& mask = *layers->selectionMask();
            const std::vector<uint8_t> edge = outlineOf(layout, mask, *texelsFor(mask.faceRes()));
            for (size_t i = 0; i < edge.size(); ++i)
                if (edge[i]) put(v.overlay, i, 255, 220, 40, 255);
        } else {
            notes.push_back("no selection mask on this output");
        }
    }
    if (show.brightest) {
        // ω_c: the foreground's brightest texel (§3.2's "direction of maximum intensity");
        // an EnvMap's own brightest direction.
        const CubeMap& fg = layers ? layers->foreground() : *v.map;
        v.markers.push_back(marker(layout, MapMarker::Kind::Brightest, fg.brightestDirection(), "ω_c"));
    }
    if (show.translation && layers && layers->translationMarks()) {
        const TranslationMarks& t = *layers->translationMarks();
        v.markers.push_back(marker(layout, MapMarker::Kind::Reference, t.reference, "ω_r"));
        v.markers.push_back(marker(layout, MapMarker::Kind::Target, t.target, "ω_t"));
        if (glm::length(t.applied - t.target) > 1e-4f)
            v.markers.push_back(marker(layout, MapMarker::Kind::Applied, t.applied, "ω_r′"));
        if (t.hasPivot) v.markers.push_back(marker(layout, MapMarker::Kind::Pivot, t.pivotDirection, "pivot"));
        v.arrows = greatCirclePath(layout, t.reference, t.target);
    }
    for (size_t i = 0; i < notes.size(); ++i) v.note += (i ? "; " : "") + notes[i];
    return v;
}

std::optional<MapReadout> readMap(const MapView& view, Vec2 p) {
    if (!view.map) return std::nullopt;
    const auto d = view.layout.direction(p);
    if (!d) return std::nullopt;
    MapReadout r;
    r.direction = *d;
    const Vec2 ae = azimuthElevation(*d);
    r.azimuth = ae.x;
    r.elevation = ae.y;
    r.texel = uint32_t(view.map->texelIndexOf(*d));
    r.radiance = (*view.map)[r.texel];
    return r;
}

}  // namespace envy::nodes
