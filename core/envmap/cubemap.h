#pragma once
/// \file The one cube-map type of envyLight, with OpenEXR's face conventions.
///
/// Faces are stored in OpenEXR's order (ImfEnvmap.h, `Imf::CubeMapFace`), +Y is up.
/// A texel (i, j) of face f covers the face-plane cell [a0,a1]×[b0,b1] with
/// a = 2(i + u)/N − 1, b = 2(j + v)/N − 1, u,v ∈ [0,1]; its centre is at u = v = ½
/// (cell-centred, as renderers sample; OpenEXR itself puts the first and last texel
/// centres on the face edges — the layout and orientation below are OpenEXR's).
/// The direction of face-plane point (a, b) is, before normalisation:
///
///     face   index  direction        file rows (OpenEXR cube, N wide, 6N tall)
///     +X     0      ( 1,  a,  b)     0  .. N-1     ┌────┐
///     −X     1      (−1,  a,  b)     N  .. 2N-1    │ +X │
///     +Y     2      ( a,  1,  b)     2N .. 3N-1    │ −X │
///     −Y     3      ( a, −1,  b)     3N .. 4N-1    │ +Y │  each face is flipped in
///     +Z     4      ( a,  b,  1)     4N .. 5N-1    │ −Y │  the file as Imf::CubeMap::
///     −Z     5      ( a,  b, −1)     5N .. 6N-1    │ +Z │  pixelPosition() says
///                                                  │ −Z │
///                                                  └────┘
/// Texel storage is face-major, then j (b), then i (a): index = (f·N + j)·N + i.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/util/math.h"

namespace envy {

enum class Face : uint8_t { PosX = 0, NegX, PosY, NegY, PosZ, NegZ };
constexpr int kFaceCount = 6;

/// A point on the cube: face and face-plane coordinates a, b in [−1, 1].
struct CubeCoord {
    Face face;
    float a;
    float b;
};

/// Face and face-plane coordinates of a (not necessarily unit) direction.
CubeCoord cubeCoordOf(const Vec3& dir);
/// Unit direction of a face-plane point.
Vec3 directionOf(Face face, float a, float b);

/// Per-resolution tables shared by all maps of that resolution (built once, thread-safe).
struct CubeGeometry {
    int faceRes = 0;
    std::vector<Vec3> directions;   ///< unit texel-centre directions
    std::vector<float> solidAngles;  ///< exact texel solid angles (sum to 4π)
    static const CubeGeometry& of(int faceRes);
};

/// Exact solid angle of a face-plane rectangle [a0,a1]×[b0,b1] (projected onto the sphere).
double faceRectSolidAngle(double a0, double b0, double a1, double b1);

/// RGB float cube map of any face resolution.
class CubeMap {
public:
    CubeMap() = default;
    explicit CubeMap(int faceRes, Rgb fill = Rgb(0));

    int faceRes() const { return n_; }
    size_t texelCount() const { return texels_.size(); }
    bool empty() const { return texels_.empty(); }

    size_t index(Face f, int i, int j) const { return (size_t(f) * size_t(n_) + size_t(j)) * size_t(n_) + size_t(i); }
    Rgb& at(Face f, int i, int j) { return texels_[index(f, i, j)]; }
    const Rgb& at(Face f, int i, int j) const { return texels_[index(f, i, j)]; }
    Rgb& operator[](size_t k) { return texels_[k]; }
    const Rgb& operator[](size_t k) const { return texels_[k]; }

    std::span<Rgb> texels() { return texels_; }
    std::span<const Rgb> texels() const { return texels_; }
    /// Non-owning view of one face, N×N, row j then column i.
    std::span<Rgb> face(Face f) { return std::span<Rgb>(texels_).subspan(size_t(f) * size_t(n_) * size_t(n_), size_t(n_) * size_t(n_)); }
    std::span<const Rgb> face(Face f) const { return std::span<const Rgb>(texels_).subspan(size_t(f) * size_t(n_) * size_t(n_), size_t(n_) * size_t(n_)); }

    /// The shared tables of this resolution (looked up once per map, not per call).
    const CubeGeometry& geometry() const { return geometry_ ? *geometry_ : CubeGeometry::of(n_); }
    Vec3 direction(size_t k) const { return geometry().directions[k]; }
    float solidAngle(size_t k) const { return geometry().solidAngles[k]; }

    /// Texel index containing a direction.
    size_t texelIndexOf(const Vec3& dir) const;
    /// Nearest-texel lookup.
    Rgb sampleNearest(const Vec3& dir) const;
    /// Bilinear lookup (clamped at face edges).
    Rgb sampleBilinear(const Vec3& dir) const;
    /// The four texels sampleBilinear(\p dir) reads and their weights (summing to 1), for a
    /// caller that reads many maps of this resolution at the same directions.
    void bilinearTaps(const Vec3& dir, std::array<uint32_t, 4>& index, std::array<float, 4>& weight) const;

    /// ∫ L dω per channel.
    Rgb integral() const;
    /// Solid-angle-weighted mean radiance per channel (∫L dω / 4π).
    Rgb mean() const;
    /// The paper's L̄: mean of average(L) over the sphere.
    float meanIntensity() const;
    /// Direction of the brightest texel (by luminance).
    Vec3 brightestDirection() const;

    bool hasNonFinite() const;

    CubeMap& operator+=(const CubeMap& o);
    CubeMap& operator-=(const CubeMap& o);
    CubeMap& operator*=(const Rgb& s);

private:
    int n_ = 0;
    const CubeGeometry* geometry_ = nullptr;  // tables are never freed, so copies may share it
    std::vector<Rgb> texels_;
};

CubeMap operator+(CubeMap a, const CubeMap& b);
CubeMap operator-(CubeMap a, const CubeMap& b);
CubeMap operator*(CubeMap a, const Rgb& s);

}  // namespace envy
