#pragma once
/// \file The viewer's map views without a widget: any EnvMap or Layers output drawn as a
/// lat-long map or as the paper's two hemispheres (Fig. 2, second column), with overlays
/// each toggled — the selection mask's outline, Δ (green positive, red negative, Fig. 2),
/// the brightest direction ω_c of the foreground and, for the translation nodes, ω_r → ω_t
/// and the pivot's direction (§3.2) — and what the cursor reads over the map.
///
/// Everything is in image points of a MapLayout (core/envmap/map_projection.h): the GUI
/// only encodes the image for display and paints the overlay and the marks where they say.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/envmap/map_projection.h"
#include "nodes/value.h"

namespace envy::nodes {

/// "sum", "fg", "bg" (also "foreground", "background"): what of a Layers value is shown.
ImageLayer parseImageLayer(const std::string& s, const std::string& where);
/// "sum", "foreground", "background": the names envy.Render's "show" takes.
const char* toString(ImageLayer layer);

/// The map \p v shows for \p layer: an EnvMap's map (for any layer), or a Layers value's
/// Lf, Lb or Lf + Lb. Throws envy::Error at \p where for an Image or a Scene (no map).
std::shared_ptr<const CubeMap> viewedMap(const ValuePtr& v, ImageLayer layer, const std::string& where);

struct MapOverlayToggles {
    bool outline = true;      ///< the selection mask's boundary
    bool delta = false;       ///< Δ of the nearest Select upstream
    bool brightest = true;    ///< ω_c, the foreground's brightest direction
    bool translation = true;  ///< ω_r → ω_t and the pivot's direction
};

/// A direction marked on the map.
struct MapMarker {
    enum class Kind { Brightest, Reference, Target, Applied, Pivot };
    Kind kind = Kind::Brightest;
    Vec3 direction{0};
    Vec2 position{0};  ///< image point (MapLayout::position)
    std::string label;  ///< "ω_c", "ω_r", "ω_t", "ω_r′" (at the node's amount), "pivot"
};

/// What to draw: the viewed output and what the overlays read.
struct MapViewInputs {
    ValuePtr value;  ///< an EnvMap or a Layers output
    ImageLayer layer = ImageLayer::Sum;
    /// Δ as envy.Select's "delta" output holds it (deltaView: green = Δ > 0, red = Δ < 0);
    /// null when no Select is upstream.
    std::shared_ptr<const CubeMap> delta;
};

struct MapView {
    MapLayout layout;
    std::shared_ptr<const CubeMap> map;  ///< the map shown (readouts read it)
    ImageRgb image;                       ///< linear radiance drawn in the layout
    /// Straight-alpha RGBA8, width × height: the outline and Δ over the image (all zero
    /// where nothing is drawn).
    std::vector<uint8_t> overlay;
    std::vector<MapMarker> markers;
    /// Polylines in image points along the great circle ω_r → ω_t, split where the
    /// projection jumps (the lat-long seam, between the discs); the last point is the head.
    std::vector<std::vector<Vec2>> arrows;
    /// What a toggled overlay could not show, for the status line ("" if nothing).
    std::string note;
};

/// Draws \p in in \p layout with the overlays \p show asks for. Throws envy::Error for an
/// output with no map (see viewedMap()).
MapView makeMapView(const MapViewInputs& in, const MapLayout& layout, const MapOverlayToggles& show);

/// Per pixel of \p layout, 1 where the mask (any channel nonzero, nearest texel at the pixel
/// centre) is set and a 4-neighbour pixel showing a direction is not: the boundary of the
/// mask as drawn. Lat-long rows wrap at the seam.
std::vector<uint8_t> maskOutline(const MapLayout& layout, const CubeMap& mask);

/// Fills \p rgba (straight alpha, layout size) where \p delta (a deltaView map) is nonzero:
/// green where Δ > 0, red where Δ < 0, opacity growing with |Δ| (√ of its share of the
/// largest), as the paper's Fig. 2 draws it.
void paintDelta(const MapLayout& layout, const CubeMap& delta, std::vector<uint8_t>& rgba);

/// The great circle from \p a to \p b in image points, \p steps segments, split into
/// pieces where the projection is discontinuous.
std::vector<std::vector<Vec2>> greatCirclePath(const MapLayout& layout, const Vec3& a, const Vec3& b, int steps = 64);

/// What the cursor at image point \p p reads.
struct MapReadout {
    Vec3 direction{0};
    float azimuth = 0, elevation = 0;  ///< degrees (azimuthElevation)
    uint32_t texel = 0;                ///< the map's texel under the cursor
    Rgb radiance{0};                   ///< that texel's value
};
/// Nothing where the image shows no direction.
std::optional<MapReadout> readMap(const MapView& view, Vec2 p);

}  // namespace envy::nodes
