#pragma once
/// \file Integration of one surface point's transport over the light cube's texels.
///
/// For a shading point x with outgoing direction ω_o, texel j of the 6·N² light cube gets
/// (§3, DESIGN.md "Conventions")
///
///     T_j = ∫_{texel j} ρ_x(ω → ω_o) max(0, ω·n_s) [ω·n_g > 0] dω  ·  V_x(ω_j)
///
/// n_s the shading normal, n_g the geometric one: directions below the geometric horizon
/// would hit the surface itself, so the integration domain is clipped there exactly (for a
/// flat or convex surface that *is* the visibility), and the remaining visibility is one
/// point sample per texel, taken by the caller (precompute.cpp) along TexelTerm::direction.
///
/// The modified-Phong BRDF splits into two parts, integrated separately:
///  - diffuse kd/π: ∫ max(0, ω·n_s) dω over a spherical polygon has a closed form
///    (Lambert / Arvo: ½ Σ_edges θ_e·(n·u_e)), so texels are integrated *exactly*, including
///    those cut by either horizon (the polygon is clipped against both planes first). This
///    is what makes a white furnace come out at the albedo at any light resolution.
///  - specular ks·(e+2)/(2π)·cosᵉα: Gauss–Legendre quadrature on k×k nodes of the texel,
///    k chosen per texel so that nodes are at most half the lobe's width (σ ≈ 1/√e) and
///    0.12 rad apart; texels farther from the mirror direction than the lobe's 10⁻⁴
///    cut-off get nothing. Exponents up to the paper's 500 (and beyond) are therefore
///    integrated without texel aliasing at any N (k is capped at 64, which covers e = 500
///    down to N = 2, e = 10⁴ down to N ≈ 8).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/scene/scene.h"

namespace envy {

/// Per-resolution tables of the light texels the integrator needs (built once, shared).
struct TexelTables {
    int faceRes = 0;
    std::vector<Vec3> centres;                     ///< unit texel-centre directions (CubeGeometry's)
    std::vector<float> centreX, centreY, centreZ;  ///< the same, as structure of arrays
    std::vector<std::array<Vec3, 4>> corners;      ///< unit corner directions, counter-clockwise in (a, b)
    std::vector<float> sinRadius;                  ///< sin of the largest centre–corner angle
    std::vector<float> cosRadius;                  ///< its cosine
    std::vector<float> solidAngles;                ///< exact texel solid angles
    std::vector<Vec3> firstMoments;                ///< W_j = ∫_texel ω dω (exact, Arvo's formula)
    std::vector<float> sideAngles;                 ///< √Ω_j, the texel's angular size

    size_t texelCount() const { return centres.size(); }
    static const TexelTables& of(int faceRes);
};

/// A point to integrate: where, which way it faces, who looks at it, what it is made of.
struct ShadingPoint {
    Vec3 position{0};
    Vec3 shadingNormal{0, 1, 0};    ///< unit, on the geometric normal's side
    Vec3 geometricNormal{0, 1, 0};  ///< unit, on the viewer's side
    Vec3 toViewer{0, 1, 0};         ///< unit ω_o
    Material material;
};

/// One texel with non-zero potential transport: T_j = kd·diffuse + ks·specular times the
/// visibility along \p direction (inside the texel's part above both horizons).
struct TexelTerm {
    uint32_t texel = 0;
    float diffuse = 0;   ///< ∫ max(0, ω·n_s)/π dω over the clipped texel
    float specular = 0;  ///< ∫ (e+2)/(2π)·max(0, ω·r)ᵉ·max(0, ω·n_s) dω over the clipped texel
    Vec3 direction{0};   ///< unit direction to trace visibility along
};

/// Integrates shading points over the texels of one light resolution. Reusable, not
/// thread-safe (it owns scratch memory): use one per thread.
class TexelIntegrator {
public:
    explicit TexelIntegrator(int lightFaceRes);

    /// Appends, in increasing texel order, a term for every texel with non-zero transport
    /// for \p point (texels fully below either horizon, and texels where both BRDF parts
    /// vanish, are left out: they need no visibility ray).
    void integrate(const ShadingPoint& point, std::vector<TexelTerm>& out);

    /// Adds weight·T_j to \p row[j] for an unoccluded point (V = 1 everywhere).
    void accumulateUnoccluded(const ShadingPoint& point, float weight, std::span<Rgb> row);

    const TexelTables& tables() const { return tables_; }

    /// Lobe energy left out beyond the cut-off angle, relative to the lobe's integral.
    static constexpr double kLobeCutoff = 1e-4;
    /// Quadrature nodes per lobe width σ = 1/√e along each axis (2: nodes ≤ σ/2 apart).
    static constexpr double kSubcellsPerSigma = 2.0;
    /// Largest angle (radians) between quadrature nodes, whatever the lobe: broad lobes
    /// times the cosine still curve across the large texels of low light resolutions.
    static constexpr double kMaxNodeSpacing = 0.12;
    /// Largest k (k×k nodes per texel); k is 1 or even.
    static constexpr int kMaxSubdivision = 64;
    /// Smallest k for the specular part of a texel cut by a horizon or by the lobe's own
    /// edge (cos α = 0, a kink for small exponents).
    static constexpr int kHorizonSubdivision = 4;

private:
    float specularIntegral(uint32_t texel, int k, const ShadingPoint& p, const Vec3& mirror,
                           bool clipped) const;

    const TexelTables& tables_;
    std::vector<TexelTerm> scratch_;
    std::vector<uint8_t> classes_;
};

/// ∫ ω dω over the spherical polygon whose vertices are the (not necessarily unit)
/// directions \p v, in either winding; exact (Arvo 1995). Exposed for tests.
DVec3 sphericalPolygonFirstMoment(std::span<const DVec3> v);

/// Clips the polygon of directions \p in to the hemisphere n·ω ≥ 0 (Sutherland–Hodgman:
/// the clip plane passes through the origin, so edges stay great-circle arcs).
/// Returns the vertex count written to \p out (capacity in.size() + 1).
size_t clipToHemisphere(std::span<const DVec3> in, const DVec3& n, std::span<DVec3> out);

}  // namespace envy
