#pragma once
/// \file Float vectors (GCC/Clang vector extensions) for the inner loops of selection,
/// fill-in and blur: 16 lanes where the build targets AVX-512, else 8. The build's -O2
/// only vectorises trivially countable loops, so the hot loops are written over these
/// explicitly; without AVX the compiler lowers them to narrower instructions, so they
/// are portable. Arrays fed to these loops are padded to a multiple of kWidth.
#include <cstdint>
#include <cstring>

namespace envy::simd {

#if defined(__AVX512F__)
constexpr int kWidth = 16;
#else
constexpr int kWidth = 8;
#endif

typedef float fv __attribute__((vector_size(kWidth * 4)));
typedef int32_t iv __attribute__((vector_size(kWidth * 4)));

inline fv splat(float v) { return fv{} + v; }
inline iv splatInt(int32_t v) { return iv{} + v; }
inline fv load(const float* p) {
    fv v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline void store(float* p, fv v) { std::memcpy(p, &v, sizeof v); }
inline float sum(fv v) {
    float s = 0;
    for (int i = 0; i < kWidth; ++i) s += v[i];
    return s;
}
inline fv max(fv a, fv b) { return a > b ? a : b; }
inline fv min(fv a, fv b) { return a < b ? a : b; }

/// 1/√x for x > 0 (normal floats), to float precision: the classic bit-level first guess
/// refined by three Newton steps (relative error 3·10⁻², 2·10⁻³, 5·10⁻⁶, below 10⁻⁷).
inline fv rsqrt(fv x) {
    iv bits;
    std::memcpy(&bits, &x, sizeof bits);
    bits = splatInt(0x5f375a86) - (bits >> 1);
    fv y;
    std::memcpy(&y, &bits, sizeof y);
    const fv half = splat(0.5f) * x;
    for (int i = 0; i < 3; ++i) y = y * (splat(1.5f) - half * y * y);
    return y;
}

/// 2^t for t ≤ 0 (t below −124 gives about 2⁻¹²⁴, not 0: callers only sum these),
/// relative error below 3·10⁻⁶: adding 1.5·2²³ rounds t to the nearest integer n in the
/// low mantissa bits (no conversions), 2^f for f = t − n ∈ [−½, ½] is a degree-4
/// minimax polynomial (relative error 2.6·10⁻⁶) and 2^n goes into the exponent bits.
inline fv exp2NonPositive(fv t) {
    t = max(t, splat(-124.0f));
    const fv magic = splat(12582912.0f);
    const fv r = t + magic;
    const fv f = t - (r - magic);
    fv p = splat(0.009570101908f);
    p = p * f + splat(0.05591786032f);
    p = p * f + splat(0.2402474483f);
    p = p * f + splat(0.6931218147f);
    p = p * f + splat(0.9999992614f);
    iv rb, mb, pb;
    std::memcpy(&rb, &r, sizeof rb);
    std::memcpy(&mb, &magic, sizeof mb);
    std::memcpy(&pb, &p, sizeof pb);
    pb += (rb - mb) << 23;
    fv out;
    std::memcpy(&out, &pb, sizeof out);
    return out;
}

/// e^x for x ≤ 0 (x below −85 gives 0), relative error below 10⁻⁵ (3·10⁻⁶ near 0; the
/// rest is the rounding of x·log₂e).
inline fv expNonPositive(fv x) {
    const fv out = exp2NonPositive(x * splat(1.44269504088896341f));
    return x < splat(-85.0f) ? splat(0.0f) : out;
}

}  // namespace envy::simd
