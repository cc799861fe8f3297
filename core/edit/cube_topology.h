#pragma once
/// \file Neighbourhoods on the cube map across face edges: texel adjacency, seamless
/// bilinear taps, connected components, and tiles with bounding cones for culling.
///
/// Everything here is a per-resolution table built once (thread-safe) on top of
/// envy::CubeGeometry, in envy::CubeMap's texel order (face, j, i). A texel's neighbour
/// across a face edge is the texel of the adjacent face that touches it along that edge;
/// the four cube corners, where three faces meet, have no diagonal partner.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/envmap/cubemap.h"

namespace envy {

/// Four texels and weights summing to 1: a bilinear read, seamless across face edges.
struct BilinearTaps {
    std::array<uint32_t, 4> index{};
    std::array<float, 4> weight{};
};

/// A bounding cone of directions: every direction of the region is within \p radius
/// (radians) of the unit \p axis.
struct Cone {
    Vec3 axis{0, 0, 1};
    float radius = 0;
};

/// Per-resolution cube-map adjacency and lookup tables.
class CubeTopology {
public:
    /// The tables of face resolution \p faceRes (built on first use, then shared).
    static const CubeTopology& of(int faceRes);

    int faceRes() const { return n_; }
    size_t texelCount() const { return neighbours_.size(); }

    /// The four edge-adjacent texels of \p texel: −i, +i, −j, +j (crossing face edges).
    const std::array<uint32_t, 4>& neighbours(uint32_t texel) const { return neighbours_[texel]; }
    /// Texel containing \p dir (same rule as CubeMap::texelIndexOf).
    uint32_t texelOf(const Vec3& dir) const;
    /// Bilinear taps at \p dir between texel centres; a tap past a face edge is the texel
    /// across that edge, a tap past a cube corner is dropped and the rest renormalised.
    BilinearTaps bilinear(const Vec3& dir) const;
    /// Unit direction of face-plane point (a, b) of \p texel's face, given in texel units
    /// (x = i + ½ is the centre of column i), valid past the face edges too.
    Vec3 directionAt(Face face, float x, float y) const;

    /// Directions as structure-of-arrays (for vectorised loops) and solid angles.
    std::span<const float> dirX() const { return dx_; }
    std::span<const float> dirY() const { return dy_; }
    std::span<const float> dirZ() const { return dz_; }
    std::span<const float> solidAngles() const { return geometry_->solidAngles; }
    std::span<const Vec3> directions() const { return geometry_->directions; }
    /// Largest angle between a texel's centre and its corners (radians).
    float texelRadius(uint32_t texel) const { return radius_[texel]; }

private:
    explicit CubeTopology(int faceRes);
    uint32_t acrossEdge(Face f, int i, int j, int di, int dj) const;

    int n_;
    const CubeGeometry* geometry_;  ///< CubeGeometry::of(n_), held (its lookup takes a lock)
    std::vector<std::array<uint32_t, 4>> neighbours_;
    std::vector<float> dx_, dy_, dz_, radius_;
};

/// Bounding cone of the face-plane rectangle of texels [i0, i1) × [j0, j1) of \p face.
Cone faceRectCone(int faceRes, Face face, int i0, int j0, int i1, int j1);

/// Labels the 4-connected components (across face edges) of the texels where
/// \p selected is non-zero: label[k] ∈ [0, count) or −1 for unselected texels.
struct Components {
    std::vector<int32_t> label;
    int32_t count = 0;
};
Components connectedComponents(int faceRes, std::span<const uint8_t> selected);

/// Square tiles of T×T texels (T = 4 where the face resolution allows, else 2 or 1),
/// each with a bounding cone, and tile adjacency across face edges: the tiles of
/// resolution N are exactly the texels of resolution N/T.
class CubeTiles {
public:
    static const CubeTiles& of(int faceRes);

    int faceRes() const { return n_; }
    int tileSize() const { return t_; }
    int tileRes() const { return n_ / t_; }
    size_t tileCount() const { return cones_.size(); }
    const Cone& cone(uint32_t tile) const { return cones_[tile]; }
    /// cos and sin of cone(tile).radius.
    float cosRadius(uint32_t tile) const { return cosRadius_[tile]; }
    float sinRadius(uint32_t tile) const { return sinRadius_[tile]; }
    /// Texel indices of \p tile, row-major in the tile (T² entries).
    std::span<const uint32_t> texels(uint32_t tile) const {
        return std::span<const uint32_t>(texels_).subspan(size_t(tile) * t_ * t_, size_t(t_) * t_);
    }
    /// Tile containing \p dir.
    uint32_t tileOf(const Vec3& dir) const { return CubeTopology::of(n_ / t_).texelOf(dir); }
    const CubeTopology& tileTopology() const { return CubeTopology::of(n_ / t_); }

    /// Appends to \p out every tile whose cone comes within \p angle of cone \p c,
    /// found by flooding the tile adjacency from the tile containing c.axis. \p stamp
    /// is per-caller scratch (tileCount() entries, any content) with \p generation a
    /// value not used before in it.
    void tilesNear(const Cone& c, float angle, std::vector<uint32_t>& out, std::vector<uint32_t>& stamp,
                   uint32_t generation) const;

private:
    explicit CubeTiles(int faceRes);
    int n_, t_;
    std::vector<Cone> cones_;
    std::vector<float> cosRadius_, sinRadius_;
    std::vector<uint32_t> texels_;
};

/// Angle between unit vectors, accurate for small angles.
inline float angleBetween(const Vec3& a, const Vec3& b) {
    return 2.0f * std::asin(std::min(1.0f, 0.5f * glm::length(a - b)));
}

}  // namespace envy
