#pragma once
/// \file Bulk float ↔ half conversion for the transport cache's rows (F16C when the build
/// enables it, Imath's half otherwise; both round to nearest even).
#include <cstddef>
#include <cstdint>

#if defined(__F16C__)
#include <immintrin.h>
#else
#include <Imath/half.h>
#endif

namespace envy::halfcodec {

/// out[i] = half(in[i]·scale).
inline void encode(const float* in, float scale, uint16_t* out, size_t n) {
    size_t i = 0;
#if defined(__F16C__)
    const __m256 s = _mm256_set1_ps(scale);
    for (; i + 8 <= n; i += 8) {
        const __m256 v = _mm256_mul_ps(_mm256_loadu_ps(in + i), s);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), _mm256_cvtps_ph(v, _MM_FROUND_TO_NEAREST_INT));
    }
    for (; i < n; ++i) out[i] = _cvtss_sh(in[i] * scale, _MM_FROUND_TO_NEAREST_INT);
#else
    for (; i < n; ++i) out[i] = Imath::half(in[i] * scale).bits();
#endif
}

/// out[i] = float(in[i])·scale.
inline void decode(const uint16_t* in, float scale, float* out, size_t n) {
    size_t i = 0;
#if defined(__F16C__)
    const __m256 s = _mm256_set1_ps(scale);
    for (; i + 8 <= n; i += 8) {
        const __m256 v = _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i)));
        _mm256_storeu_ps(out + i, _mm256_mul_ps(v, s));
    }
    for (; i < n; ++i) out[i] = _cvtsh_ss(in[i]) * scale;
#else
    for (; i < n; ++i) {
        Imath::half h;
        h.setBits(in[i]);
        out[i] = float(h) * scale;
    }
#endif
}

/// True if any value is ±infinity or NaN (exponent bits all set).
inline bool anyNonFinite(const uint16_t* v, size_t n) {
    uint16_t bad = 0;
    for (size_t i = 0; i < n; ++i) bad |= uint16_t((v[i] & 0x7C00u) == 0x7C00u);
    return bad != 0;
}

}  // namespace envy::halfcodec
