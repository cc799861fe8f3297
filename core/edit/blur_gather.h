#pragma once
/// \file The truncated gaussian gather behind blurMap() and gaussianGather() (blur.h) and
/// the source sets it reads. Internal to core/edit (blur.cpp, blur_gather.cpp,
/// blur_boxes.cpp).
///
/// A gather computes, for every texel ω of a destination level,
///
///     Σ_j w_j(ω) Ω_j L_j / Σ_j w_j(ω) Ω_j,   w_j(ω) ≈ e^{κ(ω·ω_j − 1)} (widened for boxes),
///
/// over source *records* j: a point ω_j carrying a solid angle Ω_j for the normalisation
/// and light Ω_jL_j for the numerator. A texel is one record; a box of texels is one
/// record at its energy centroid with a kernel widened by its spread (blur_boxes.cpp), or
/// two where its light and its solid angle are not centred alike. Records are grouped in
/// clusters with bounding spheres, clusters in the CubeTiles tiles of their level.
#include <memory>
#include <span>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/util/progress.h"

namespace envy::blur_detail {

/// Weights below this are truncated (§3.2 blur): the mass of a 2D gaussian beyond the
/// cut-off radius is the cut-off itself, so 10⁻⁴ of the kernel is dropped at most.
constexpr double kCutoff = 1e-4;

/// Angle beyond which e^{κ(cos θ − 1)} < kCutoff.
float cutoffAngle(double kappa);

/// Source records grouped for culling: per tile of CubeTiles::of(level), up to kSlots
/// clusters of records, each with a bounding sphere (tested 16 at a time). Records are
/// stored relative to their tile's axis (see the layout in blur_gather.cpp).
struct SourceSet {
    static constexpr int kSlots = 16;
    int level = 0;                  ///< face resolution whose CubeTiles group the clusters
    double kappa = 0;               ///< κ the records were built for
    float widestVariance = 0;       ///< largest spread of a record (its kernel reaches furthest)
    bool boxes = false;             ///< records in the box form (exponent quadratic in |ω − ω_j|²)
    bool quads = false;             ///< every used cluster holds exactly four records
    std::span<const float> bounds;  ///< per tile: centre x, y, z and chord radius, kSlots each
    std::span<const uint32_t> firstRecord;  ///< per tile: kSlots + 1 offsets (slot s: [s, s+1))
    std::span<const float> tileRadius;      ///< per tile: chord radius about its axis of its clusters
    std::unique_ptr<float[]> records;       ///< the records, kRecordFloats each
    std::vector<uint8_t> tileIsDark;        ///< per tile: no record carries light
    const CubeMap* nearest = nullptr;       ///< read where a kernel misses every record
    std::vector<float> ownBounds;           ///< storage of `bounds` unless shared per resolution
    std::vector<uint32_t> ownFirstRecord;   ///< storage of `firstRecord` unless shared
    std::vector<float> ownTileRadius;       ///< storage of `tileRadius` unless shared
};

/// Every texel of \p map as one record at its centre with kernel κ, clusters of 2×2.
SourceSet texelSources(const CubeMap& map, double kappa);

/// Sources for a kernel wide against the texels: the texels of \p fine merged into boxes
/// of \p level where the light is smooth, refined through the halving levels down to
/// \p fineLevel (a multiple of level, at most 8 times it, dividing the map's resolution)
/// where it is not, within \p tolerance (see blur_boxes.cpp).
SourceSet adaptiveSources(const CubeMap& fine, int level, int fineLevel, double kappa, float tolerance);

/// Σ wΩL / Σ wΩ for every texel of a \p destRes map over the records of \p sources,
/// truncated at w < kCutoff by clusters; a destination whose weights all vanish (a kernel
/// far narrower than the texels) takes the nearest texel of `sources.nearest`. No energy
/// renormalisation.
CubeMap gather(const SourceSet& sources, int destRes, ProgressFn progress);

/// The record layout, shared by the source builders. A record is kRecordFloats floats
/// (48 bytes: four records fill three cache lines), read with broadcasts at fixed offsets.
/// With b = ω_j − c (c the tile's axis) and a destination ω = c + a,
/// |ω − ω_j|² = |a|² + |b|² − 2a·b, and the exponent (in log₂) is
///   texels: s·|ω − ω_j|² = s|a|² + β + γ·a,   β = s|b|², γ = −2s·b, s = −κ·log₂e/2;
///   boxes:  c₀ + s·t + s₂·t²,   t = |ω − ω_j|² = |a|² + β + γ·a,   β = |b|², γ = −2b;
/// then the weights Ω and Ω·L.
namespace record {
enum Field { kBeta, kGx, kGy, kGz, kS, kOmega, kR, kG, kB, kS2, kC0 };
constexpr size_t kRecordFloats = 12;
constexpr double kLog2e = 1.44269504088896341;
/// Centre of an unused cluster slot: farther than any reach from every direction.
constexpr float kNowhere = 8.0f;

/// An empty set over the tiles of \p level: every slot unused, every tile dark.
SourceSet emptySet(int level, double kappa);
/// Bounding sphere (centre, chord radius) of \p points into slot \p slot of a tile's
/// \p bounds.
void bound(std::span<const Vec3> points, float* bounds, int slot);
/// Each tile's chord radius about its axis enclosing all its used clusters, from ownBounds.
void boundTiles(SourceSet& s);
}  // namespace record

}  // namespace envy::blur_detail
