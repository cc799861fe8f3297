#pragma once
/// \file The foreground/background split of an environment map (§3.1) and the selection
/// context that later operations (contrast, translation) read.
#include <cstdint>
#include <memory>
#include <string>

#include "core/edit/stroke_transport.h"
#include "core/edit/strokes.h"
#include "core/envmap/cubemap.h"

namespace envy {

/// Which lighting feature a selection is after (§3.1). Auto is not in the paper: it
/// picks Highlight when the in stroke renders brighter than the out stroke, else Shadow.
enum class FeatureKind { Highlight, Shadow, Auto };
/// Per-channel masks (as in the paper) or one mask from luminance for all three.
enum class ChannelMode { Rgb, Luminance };
/// Which layer an edit acts on.
enum class LayerTarget { Foreground, Background };

/// "highlight", "shadow", "auto"; "rgb", "luminance"; "foreground", "background".
const char* toString(FeatureKind k);
const char* toString(ChannelMode m);
const char* toString(LayerTarget t);
/// Inverse of toString(); throws envy::Error at \p where listing the accepted names.
FeatureKind parseFeatureKind(const std::string& s, const std::string& where);
ChannelMode parseChannelMode(const std::string& s, const std::string& where);
LayerTarget parseLayerTarget(const std::string& s, const std::string& where);

/// What a selection was made from, for the operations that follow it.
struct SelectionContext {
    StrokeSet strokes;
    StrokeTransport in, out;  ///< t̄_in, t̄_out (rows at N and densities at the edit resolution)
    FeatureKind kind = FeatureKind::Highlight;  ///< as resolved (never Auto)
    ChannelMode channels = ChannelMode::Rgb;
    float epsilon = 0;        ///< the threshold used, in radiance·sr⁻¹ (see selection.h)
    float meanIntensity = 0;  ///< L̄ of the selected map
    float meanAlbedo = 0;     ///< ρ̄ of the scene
    float epsScale = 1;
    Rgb renderedIn{0}, renderedOut{0};  ///< mean rendered colour of each stroke under L
    uint64_t transportKey = 0;          ///< TransportSource::key() of the rows
};

/// L = foreground + background, with the context of the selection that made them.
struct Layers {
    CubeMap foreground;
    CubeMap background;
    std::shared_ptr<const SelectionContext> context;

    CubeMap& layer(LayerTarget t) { return t == LayerTarget::Foreground ? foreground : background; }
    const CubeMap& layer(LayerTarget t) const {
        return t == LayerTarget::Foreground ? foreground : background;
    }
    /// foreground + background.
    CubeMap sum() const { return foreground + background; }
};

/// Splits \p total into (total − b, b') such that (total − b) + b' == total exactly in
/// float for every texel and channel: b' = total − (total − b) (Sterbenz: one of the two
/// subtractions is exact). Used wherever a layer is derived as a complement.
void exactComplement(const CubeMap& total, CubeMap& b, CubeMap& a);

}  // namespace envy
