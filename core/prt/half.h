#pragma once
/// \file IEEE 754 binary16 ("half", f16) conversion, portable (no F16C needed).
///
/// The compressed transport stores its values as f16 (PLATFORM.md: u16 index + f16 value
/// is what gathers fastest here). The SIMD kernels convert with F16C/AVX-512 instructions;
/// these functions are the bit-exact scalar reference they are tested against.
#include <bit>
#include <cstdint>

namespace envy {

/// Nearest f16 to \p f (round half to even); overflow gives ±inf, NaN stays NaN.
inline uint16_t floatToHalf(float f) {
    const uint32_t x = std::bit_cast<uint32_t>(f);
    const uint32_t sign = (x >> 16) & 0x8000u;
    const uint32_t absx = x & 0x7FFFFFFFu;
    if (absx >= 0x7F800000u) return uint16_t(sign | 0x7C00u | (absx > 0x7F800000u ? 0x200u : 0u));
    if (absx >= 0x477FF000u) return uint16_t(sign | 0x7C00u);  // rounds to ≥ 65520: inf
    if (absx < 0x38800000u) {
        // Subnormal half (or zero): value = m·2⁻²⁴; add the implicit bit and shift with
        // round-to-nearest-even by hand.
        if (absx < 0x33000000u) return uint16_t(sign);  // below half the smallest subnormal
        const uint32_t e = absx >> 23;
        const uint32_t m = (absx & 0x7FFFFFu) | 0x800000u;
        const uint32_t shift = 126u - e;  // 14..24 for e in [102, 112]
        uint32_t h = m >> shift;
        const uint32_t rem = m & ((1u << shift) - 1u);
        const uint32_t half = 1u << (shift - 1u);
        if (rem > half || (rem == half && (h & 1u))) ++h;
        return uint16_t(sign | h);
    }
    // Normal: rebias the exponent (127 → 15) and round the 13 dropped mantissa bits.
    uint32_t h = ((absx - 0x38000000u) >> 13);
    const uint32_t rem = absx & 0x1FFFu;
    if (rem > 0x1000u || (rem == 0x1000u && (h & 1u))) ++h;  // a carry into the exponent is right
    return uint16_t(sign | h);
}

/// Exact float value of f16 bits \p h.
inline float halfToFloat(uint16_t h) {
    const uint32_t sign = uint32_t(h & 0x8000u) << 16;
    const uint32_t e = (h >> 10) & 0x1Fu;
    const uint32_t m = h & 0x3FFu;
    if (e == 0) {
        // ±0 or subnormal m·2⁻²⁴: exact in float through the multiply.
        const float v = float(m) * (1.0f / 16777216.0f);
        return sign ? -v : v;
    }
    if (e == 31) return std::bit_cast<float>(sign | 0x7F800000u | (m << 13));
    return std::bit_cast<float>(sign | ((e + 112u) << 23) | (m << 13));
}

/// Unit roundoff of f16 for normal values: |halfToFloat(floatToHalf(x)) − x| ≤ 2⁻¹¹·|x|.
constexpr float kHalfUnitRoundoff = 1.0f / 2048.0f;
/// Absolute rounding bound in the subnormal range: half the subnormal spacing, 2⁻²⁵.
constexpr float kHalfSubnormalBound = 1.0f / 33554432.0f;

}  // namespace envy
