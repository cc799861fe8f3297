#pragma once
/// \file The two ways envyLight draws an environment map as a flat image — a lat-long map
/// and the paper's two hemispheres (Fig. 1, Fig. 2) — with the mapping between a point of
/// the image and a direction both ways, so a viewer can read what is under the cursor and
/// place marks on the map.
///
///     lat-long (2S × S)                     hemispheres (2S × S)
///     ┌──────────────────────────┐          ┌─────────────┬─────────────┐
///     │ +Y row 0                 │          │    −Z       │    +Z       │
///     │        +Z in the centre, │          │ −X (+Y) +X  │ −X (−Y) +X  │
///     │  x grows towards −X      │          │    +Z       │    −Z       │
///     │ −Y last row              │          │ top, above  │ bottom,below│
///     └──────────────────────────┘          └─────────────┴─────────────┘
/// Lat-long follows core/envmap/latlong.h (OpenEXR's Imf::LatLongMap, cell-centred pixels);
/// hemispheres are angular (equidistant) discs of radius S/2, as hemispheres() draws them.
#include <optional>
#include <string>

#include "core/envmap/cubemap.h"
#include "core/image/image.h"

namespace envy {

enum class MapProjection { LatLong, Hemispheres };

/// "latlong", "hemispheres"; the inverse throws envy::Error at \p where naming the choices.
const char* toString(MapProjection p);
MapProjection parseMapProjection(const std::string& s, const std::string& where);

/// A projection at one size: the image is 2·size × size pixels; pixel (x, y) spans
/// [x, x+1]×[y, y+1] in image points.
struct MapLayout {
    MapProjection projection = MapProjection::LatLong;
    int size = 256;

    int width() const { return 2 * size; }
    int height() const { return size; }
    /// The unit direction at image point \p p, or nothing where the image shows no direction
    /// (outside the image; between and around the hemisphere discs).
    std::optional<Vec3> direction(Vec2 p) const;
    /// The image point where \p dir is drawn (on the top disc for y ≥ 0, the bottom disc
    /// for y < 0). \p dir need not be unit; a zero vector gives nothing.
    std::optional<Vec2> position(const Vec3& dir) const;
};

/// The direction of the point (u, v) ∈ [−1, 1]² of a hemisphere disc (r = |(u, v)| ≤ 1):
/// angular projection, the distance from the centre is the angle from the pole. Top (+Y)
/// seen from above: +X right, −Z up; bottom (−Y) seen from below: +X right, +Z up.
Vec3 hemisphereDirection(float u, float v, bool top);

/// Azimuth and elevation of \p dir in degrees: elevation = asin(y) ∈ [−90, 90] above the
/// horizon (+Y up); azimuth = atan2(x, z) ∈ (−180, 180], 0 towards +Z and 90 towards +X
/// (the lat-long map's longitude, OpenEXR's convention).
Vec2 azimuthElevation(const Vec3& dir);

/// \p src drawn in \p layout: hemispheres() for the hemispheres, cubeToLatLong() for the
/// lat-long map (the same resamplers the CLI writes maps and delta.png with).
ImageRgb projectMap(const CubeMap& src, const MapLayout& layout);

}  // namespace envy
