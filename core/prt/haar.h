#pragma once
/// \file Orthonormal 2D non-standard Haar wavelets on the faces of a cube map (Ng et al. 2003, §4).
///
/// Each N×N face (N a power of two) is transformed on its own. One level turns every 2×2
/// block (a b / c d) — a, b on row j, c, d on row j+1 — into
///
///     average  (a + b + c + d)/2     → stays in the top-left quadrant, transformed again
///     detail H (a − b + c − d)/2     → quadrant i ≥ s/2, j < s/2
///     detail V (a + b − c − d)/2     → quadrant i < s/2, j ≥ s/2
///     detail D (a − b − c + d)/2     → quadrant i ≥ s/2, j ≥ s/2
///
/// for s = N, N/2, …, 2 (the non-standard decomposition: rows and columns at the same
/// level). The 4×4 map is a Hadamard matrix over 2, so every level — and the whole
/// transform — is orthonormal: Σ x·y = Σ x̃·ỹ. That is what lets the relighting integral
/// B = Σ_j T_j·L_j be evaluated as Σ_k T̃_k·L̃_k over a few large wavelet terms.
///
/// Coefficients stay in the face's storage order (j·N + i), so coefficient indices share
/// the texel index space of envy::CubeMap: index = f·N² + j·N + i. Coefficient (0, 0) of
/// each face is its scaling coefficient, Σ face / N.
#include <cstdint>
#include <span>

#include "core/util/math.h"

namespace envy::haar {

/// True when \p n is a power of two ≥ 1 (the sizes the transform accepts).
constexpr bool isPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

/// In-place forward transform of one N×N face (row-major, j·N + i). Throws envy::Error
/// when N is not a power of two or the span is not N² long.
void forward(std::span<float> face, int n);
void forward(std::span<Rgb> face, int n);
/// In-place inverse of forward().
void inverse(std::span<float> face, int n);
void inverse(std::span<Rgb> face, int n);

/// forward() / inverse() on each of the six faces of a cube (6·N² values, CubeMap order).
void forwardCube(std::span<float> cube, int n);
void forwardCube(std::span<Rgb> cube, int n);
void inverseCube(std::span<float> cube, int n);
void inverseCube(std::span<Rgb> cube, int n);

/// Side, in texels, of the square support of face coefficient (i, j): N for the scaling
/// coefficient (0, 0) and the coarsest details, down to 2 for the finest.
int supportSide(int i, int j, int n);

/// True when cube coefficient \p index is one of the six face scaling coefficients.
inline bool isScaling(uint32_t index, int n) { return index % (uint32_t(n) * uint32_t(n)) == 0; }

}  // namespace envy::haar
