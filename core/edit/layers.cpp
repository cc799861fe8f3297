#include "core/edit/layers.h"

#include "core/util/error.h"

namespace envy {

const char* toString(FeatureKind k) {
    switch (k) {
        case FeatureKind::Highlight:
            return "highlight";
        case FeatureKind::Shadow:
            return "shadow";
        default:
            return "auto";
    }
}

const char* toString(ChannelMode m) { return m == ChannelMode::Rgb ? "rgb" : "luminance"; }

const char* toString(LayerTarget t) { return t == LayerTarget::Foreground ? "foreground" : "background"; }

FeatureKind parseFeatureKind(const std::string& s, const std::string& where) {
    if (s == "highlight") return FeatureKind::Highlight;
    if (s == "shadow") return FeatureKind::Shadow;
    if (s == "auto") return FeatureKind::Auto;
    throw Error(where, "unknown feature kind '" + s + "' (expected highlight, shadow or auto)");
}

ChannelMode parseChannelMode(const std::string& s, const std::string& where) {
    if (s == "rgb") return ChannelMode::Rgb;
    if (s == "luminance") return ChannelMode::Luminance;
    throw Error(where, "unknown channel mode '" + s + "' (expected rgb or luminance)");
}

LayerTarget parseLayerTarget(const std::string& s, const std::string& where) {
    if (s == "foreground") return LayerTarget::Foreground;
    if (s == "background") return LayerTarget::Background;
    throw Error(where, "unknown layer '" + s + "' (expected foreground or background)");
}

void exactComplement(const CubeMap& total, CubeMap& b, CubeMap& a) {
    if (b.faceRes() != total.faceRes()) throw Error("exactComplement: layers differ in resolution");
    if (a.faceRes() != total.faceRes()) a = CubeMap(total.faceRes());
    for (size_t k = 0; k < total.texelCount(); ++k) {
        a[k] = total[k] - b[k];
        b[k] = total[k] - a[k];
    }
}

}  // namespace envy
