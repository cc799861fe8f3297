#pragma once
/// \file Internal: the sparse-multiply kernels behind relightInto() (relight_kernels.cpp).
#include <cstddef>
#include <vector>

#include "core/prt/compressed_transport.h"
#include "core/prt/relight.h"

namespace envy::prt_detail {

/// Up to kMaxLayers lights relit in one pass: out[l][p] for pixels [p0, p1).
constexpr size_t kMaxLayers = 4;
struct KernelArgs {
    const CompressedTransport* transport = nullptr;
    const WaveletLight* lights[kMaxLayers] = {};
    Rgb* out[kMaxLayers] = {};
    size_t layers = 0;
    /// With layers == 2 and the AVX-512 shared-index kernel: both lights interleaved, 8
    /// floats per coefficient (r₁ g₁ b₁ 0 r₂ g₂ b₂ 0; pairTable()), so one 32-byte load
    /// per term fetches both — half the loads and shuffles of two separate gathers.
    const float* pairs = nullptr;
};

/// The interleaved table of KernelArgs::pairs for lights \p a and \p b.
std::vector<float> pairTable(const WaveletLight& a, const WaveletLight& b);
/// Whether relightRange() would use KernelArgs::pairs for \p kernel on \p transport.
bool usesPairTable(Kernel kernel, const CompressedTransport& transport, size_t layers);

/// Computes B_p = scale_p·Σ_terms q·L̃[index] + Σ_faces scaling_p,f ⊙ L̃[f·N²] for every
/// layer. \p kernel must be resolved and available.
void relightRange(Kernel kernel, const KernelArgs& args, size_t p0, size_t p1);

bool cpuHasAvx2();
bool cpuHasAvx512();

}  // namespace envy::prt_detail
