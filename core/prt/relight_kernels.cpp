#include "core/prt/relight_kernels.h"

#include <array>
#include <cstdint>

#include "core/prt/half.h"

#if defined(__x86_64__) && defined(__GNUC__)
#define ENVY_PRT_X86 1
// GCC 12 warns about the self-initialised _mm512_undefined_*() inside its own intrinsics
// headers (GCC bug 105593); the warning is about the headers, not this code.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#endif

namespace envy::prt_detail {

namespace {

// The face scaling part, exact in float32: Σ_f scaling[p][f] ⊙ L̃[f·N²].
inline Rgb scalingPart(const CompressedTransport& t, const WaveletLight& light, size_t p) {
    const float* s = &t.view().scaling[p * 18];
    const size_t face = size_t(t.lightFaceRes()) * size_t(t.lightFaceRes());
    Rgb b(0);
    for (size_t f = 0; f < 6; ++f)
        b += Rgb(s[3 * f], s[3 * f + 1], s[3 * f + 2]) * light.coefficient(f * face);
    return b;
}

const std::array<float, 65536>& halfTable() {
    static const std::array<float, 65536> table = [] {
        std::array<float, 65536> t{};
        for (uint32_t h = 0; h < 65536; ++h) t[h] = halfToFloat(uint16_t(h));
        return t;
    }();
    return table;
}

// ---- Scalar reference -------------------------------------------------------------------

template <size_t L>
void sharedScalar(const KernelArgs& a, size_t p0, size_t p1) {
    const auto& t = *a.transport;
    const auto& off = t.view().offsets;
    const uint64_t* terms = t.sharedTerms();
    const float* h2f = halfTable().data();
    for (size_t p = p0; p < p1; ++p) {
        float acc[L][3] = {};
        for (uint64_t k = off[p]; k < off[p + 1]; ++k) {
            const uint64_t w = terms[k];
            const float r = h2f[w & 0xFFFF], g = h2f[(w >> 16) & 0xFFFF], b = h2f[(w >> 32) & 0xFFFF];
            const size_t idx = size_t(w >> 48) * 4;
            for (size_t l = 0; l < L; ++l) {
                const float* lp = a.lights[l]->rgba() + idx;
                acc[l][0] += r * lp[0];
                acc[l][1] += g * lp[1];
                acc[l][2] += b * lp[2];
            }
        }
        const float s = t.view().scales[p];
        for (size_t l = 0; l < L; ++l)
            a.out[l][p] = Rgb(acc[l][0], acc[l][1], acc[l][2]) * s + scalingPart(t, *a.lights[l], p);
    }
}

template <size_t L>
void channelScalar(const KernelArgs& a, size_t p0, size_t p1) {
    const auto& t = *a.transport;
    const auto& off = t.view().offsets;
    const uint32_t* terms = t.channelTerms();
    const float* h2f = halfTable().data();
    for (size_t p = p0; p < p1; ++p) {
        float acc[L][3] = {};
        for (int c = 0; c < 3; ++c) {
            const size_t list = p * 3 + size_t(c);
            float sum[L] = {};
            for (uint64_t k = off[list]; k < off[list + 1]; ++k) {
                const uint32_t w = terms[k];
                const float v = h2f[w & 0xFFFF];
                for (size_t l = 0; l < L; ++l) sum[l] += v * a.lights[l]->channel(c)[w >> 16];
            }
            for (size_t l = 0; l < L; ++l) acc[l][c] = sum[l] * t.view().scales[list];
        }
        for (size_t l = 0; l < L; ++l)
            a.out[l][p] = Rgb(acc[l][0], acc[l][1], acc[l][2]) + scalingPart(t, *a.lights[l], p);
    }
}

#ifdef ENVY_PRT_X86

// ---- AVX-512 ----------------------------------------------------------------------------
// Shared-index terms: 4 terms (32 bytes) convert to one zmm of (r, g, b, ·) quads — the
// index lane is masked to 0 during conversion — and meet a zmm of four 16-byte light
// quads loaded by index. DRAM streams the terms; the light (384 KB at 6×64²) stays in L2.

// Software prefetch of the term stream, kPrefetchBytes ahead of the loads. The hardware
// prefetcher alone left the relight 3-4x its bandwidth bound; 4 KB ahead took the demo-size
// relight from 14-16.5 ms to ~10 ms (2 threads, same run; 2 KB: 10-12 ms, 8 KB: 10.6-11.5
// ms). A prefetch past the array's end is a hint and never faults.
constexpr size_t kPrefetchBytes = 4096;
inline void prefetchAhead(const void* at) {
    _mm_prefetch(static_cast<const char*>(at) + kPrefetchBytes, _MM_HINT_T0);
}

#define ENVY_AVX512 __attribute__((target("avx512f,fma,f16c,avx2")))

// Sums the four (r, g, b, ·) quads of a + b.
ENVY_AVX512 inline Rgb reduceQuads(__m512 a, __m512 b) {
    alignas(64) float f[16];
    _mm512_store_ps(f, _mm512_add_ps(a, b));
    return Rgb(f[0] + f[4] + f[8] + f[12], f[1] + f[5] + f[9] + f[13], f[2] + f[6] + f[10] + f[14]);
}

ENVY_AVX512 inline __m512 quads(const float* base, const uint16_t* ix) {
    __m512 v = _mm512_castps128_ps512(_mm_loadu_ps(base + 4 * size_t(ix[3])));
    v = _mm512_insertf32x4(v, _mm_loadu_ps(base + 4 * size_t(ix[7])), 1);
    v = _mm512_insertf32x4(v, _mm_loadu_ps(base + 4 * size_t(ix[11])), 2);
    return _mm512_insertf32x4(v, _mm_loadu_ps(base + 4 * size_t(ix[15])), 3);
}

template <size_t L>
ENVY_AVX512 void sharedAvx512(const KernelArgs& a, size_t p0, size_t p1) {
    const auto& t = *a.transport;
    const auto& off = t.view().offsets;
    const uint64_t* terms = t.sharedTerms();
    const float* base[L];
    for (size_t l = 0; l < L; ++l) base[l] = a.lights[l]->rgba();
    for (size_t p = p0; p < p1; ++p) {
        __m512 acc0[L], acc1[L];
        for (size_t l = 0; l < L; ++l) acc0[l] = acc1[l] = _mm512_setzero_ps();
        const uint64_t* tp = terms + off[p];
        const uint64_t* end = terms + off[p + 1];
        for (; tp < end; tp += 8) {  // lists are padded to 8 terms
            prefetchAhead(tp);  // 64 bytes: one line per iteration
            const __m512 v0 =
                _mm512_maskz_cvtph_ps(0x7777, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(tp)));
            const __m512 v1 =
                _mm512_maskz_cvtph_ps(0x7777, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(tp + 4)));
            const auto* ix = reinterpret_cast<const uint16_t*>(tp);
            for (size_t l = 0; l < L; ++l) {
                acc0[l] = _mm512_fmadd_ps(v0, quads(base[l], ix), acc0[l]);
                acc1[l] = _mm512_fmadd_ps(v1, quads(base[l], ix + 16), acc1[l]);
            }
        }
        const float s = t.view().scales[p];
        for (size_t l = 0; l < L; ++l) {
            a.out[l][p] = reduceQuads(acc0[l], acc1[l]) * s + scalingPart(t, *a.lights[l], p);
        }
    }
}

// Two lights from the interleaved pair table: per two terms one 32-byte load and one insert
// give (light₁, light₂) of term t and of term t+1; the terms' value quads are duplicated
// to match by one shuffle per two terms.
// (light₁, light₂) of coefficient i, then of coefficient j.
ENVY_AVX512 inline __m512 pairQuads(const float* pairs, uint16_t i, uint16_t j) {
    const __m512d lo = _mm512_castpd256_pd512(_mm256_loadu_pd(reinterpret_cast<const double*>(pairs + 8 * size_t(i))));
    return _mm512_castpd_ps(
        _mm512_insertf64x4(lo, _mm256_loadu_pd(reinterpret_cast<const double*>(pairs + 8 * size_t(j))), 1));
}

ENVY_AVX512 void sharedAvx512Pair(const KernelArgs& a, size_t p0, size_t p1) {
    const auto& t = *a.transport;
    const auto& off = t.view().offsets;
    const uint64_t* terms = t.sharedTerms();
    const float* pairs = a.pairs;
    for (size_t p = p0; p < p1; ++p) {
        __m512 acc0 = _mm512_setzero_ps(), acc1 = _mm512_setzero_ps();
        const uint64_t* tp = terms + off[p];
        const uint64_t* end = terms + off[p + 1];
        for (; tp < end; tp += 4) {  // lists are padded to 8 terms
            prefetchAhead(tp);
            const __m512 v = _mm512_maskz_cvtph_ps(0x7777, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(tp)));
            const auto* ix = reinterpret_cast<const uint16_t*>(tp);
            const __m512 v01 = _mm512_shuffle_f32x4(v, v, _MM_SHUFFLE(1, 1, 0, 0));  // q0 q0 q1 q1
            const __m512 v23 = _mm512_shuffle_f32x4(v, v, _MM_SHUFFLE(3, 3, 2, 2));  // q2 q2 q3 q3
            acc0 = _mm512_fmadd_ps(v01, pairQuads(pairs, ix[3], ix[7]), acc0);
            acc1 = _mm512_fmadd_ps(v23, pairQuads(pairs, ix[11], ix[15]), acc1);
        }
        alignas(64) float f[16];
        _mm512_store_ps(f, _mm512_add_ps(acc0, acc1));
        const float s = t.view().scales[p];
        a.out[0][p] = Rgb(f[0] + f[8], f[1] + f[9], f[2] + f[10]) * s + scalingPart(t, *a.lights[0], p);
        a.out[1][p] = Rgb(f[4] + f[12], f[5] + f[13], f[6] + f[14]) * s + scalingPart(t, *a.lights[1], p);
    }
}

template <size_t L>
ENVY_AVX512 void channelAvx512(const KernelArgs& a, size_t p0, size_t p1) {
    const auto& t = *a.transport;
    const auto& off = t.view().offsets;
    const uint32_t* terms = t.channelTerms();
    for (size_t p = p0; p < p1; ++p) {
        float acc[L][3];
        for (int c = 0; c < 3; ++c) {
            const size_t list = p * 3 + size_t(c);
            __m512 sum[L];
            for (size_t l = 0; l < L; ++l) sum[l] = _mm512_setzero_ps();
            for (uint64_t k = off[list]; k < off[list + 1]; k += 16) {  // padded to 16
                prefetchAhead(terms + k);
                const __m512i raw = _mm512_loadu_si512(terms + k);
                const __m512i idx = _mm512_srli_epi32(raw, 16);
                const __m512 v = _mm512_cvtph_ps(_mm512_cvtepi32_epi16(raw));
                for (size_t l = 0; l < L; ++l)
                    sum[l] = _mm512_fmadd_ps(v, _mm512_i32gather_ps(idx, a.lights[l]->channel(c), 4), sum[l]);
            }
            for (size_t l = 0; l < L; ++l) acc[l][c] = _mm512_reduce_add_ps(sum[l]) * t.view().scales[list];
        }
        for (size_t l = 0; l < L; ++l)
            a.out[l][p] = Rgb(acc[l][0], acc[l][1], acc[l][2]) + scalingPart(t, *a.lights[l], p);
    }
}

// ---- AVX2 + F16C --------------------------------------------------------------------------

#define ENVY_AVX2 __attribute__((target("avx2,fma,f16c")))

ENVY_AVX2 inline __m256 pairs(const float* base, const uint16_t* ix) {
    return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(base + 4 * size_t(ix[3]))),
                                _mm_loadu_ps(base + 4 * size_t(ix[7])), 1);
}

template <size_t L>
ENVY_AVX2 void sharedAvx2(const KernelArgs& a, size_t p0, size_t p1) {
    const auto& t = *a.transport;
    const auto& off = t.view().offsets;
    const uint64_t* terms = t.sharedTerms();
    // Clears the index half-word of each 64-bit term so it converts to +0.
    const __m128i keep = _mm_set_epi64x(0x0000FFFFFFFFFFFFll, 0x0000FFFFFFFFFFFFll);
    const float* base[L];
    for (size_t l = 0; l < L; ++l) base[l] = a.lights[l]->rgba();
    for (size_t p = p0; p < p1; ++p) {
        __m256 acc[L][2];
        for (size_t l = 0; l < L; ++l) acc[l][0] = acc[l][1] = _mm256_setzero_ps();
        const uint64_t* tp = terms + off[p];
        const uint64_t* end = terms + off[p + 1];
        for (; tp < end; tp += 8) {
            prefetchAhead(tp);
            const auto* ix = reinterpret_cast<const uint16_t*>(tp);
            for (int h = 0; h < 4; ++h) {
                const __m128i raw =
                    _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(tp + 2 * h)), keep);
                const __m256 v = _mm256_cvtph_ps(raw);
                for (size_t l = 0; l < L; ++l)
                    acc[l][h & 1] = _mm256_fmadd_ps(v, pairs(base[l], ix + 8 * h), acc[l][h & 1]);
            }
        }
        const float s = t.view().scales[p];
        for (size_t l = 0; l < L; ++l) {
            const __m256 q8 = _mm256_add_ps(acc[l][0], acc[l][1]);
            const __m128 q = _mm_add_ps(_mm256_castps256_ps128(q8), _mm256_extractf128_ps(q8, 1));
            alignas(16) float f[4];
            _mm_store_ps(f, q);
            a.out[l][p] = Rgb(f[0], f[1], f[2]) * s + scalingPart(t, *a.lights[l], p);
        }
    }
}

ENVY_AVX2 inline float hsum256(__m256 v) {
    const __m128 q = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    const __m128 d = _mm_add_ps(q, _mm_movehl_ps(q, q));
    return _mm_cvtss_f32(_mm_add_ss(d, _mm_shuffle_ps(d, d, 1)));
}

template <size_t L>
ENVY_AVX2 void channelAvx2(const KernelArgs& a, size_t p0, size_t p1) {
    const auto& t = *a.transport;
    const auto& off = t.view().offsets;
    const uint32_t* terms = t.channelTerms();
    const __m128i low16 = _mm_set1_epi32(0xFFFF);
    for (size_t p = p0; p < p1; ++p) {
        float acc[L][3];
        for (int c = 0; c < 3; ++c) {
            const size_t list = p * 3 + size_t(c);
            __m256 sum[L];
            for (size_t l = 0; l < L; ++l) sum[l] = _mm256_setzero_ps();
            for (uint64_t k = off[list]; k < off[list + 1]; k += 8) {
                prefetchAhead(terms + k);
                const __m256i raw = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(terms + k));
                const __m256i idx = _mm256_srli_epi32(raw, 16);
                const __m128i lo = _mm_and_si128(_mm256_castsi256_si128(raw), low16);
                const __m128i hi = _mm_and_si128(_mm256_extracti128_si256(raw, 1), low16);
                const __m256 v = _mm256_cvtph_ps(_mm_packus_epi32(lo, hi));
                for (size_t l = 0; l < L; ++l)
                    sum[l] = _mm256_fmadd_ps(v, _mm256_i32gather_ps(a.lights[l]->channel(c), idx, 4), sum[l]);
            }
            for (size_t l = 0; l < L; ++l) acc[l][c] = hsum256(sum[l]) * t.view().scales[list];
        }
        for (size_t l = 0; l < L; ++l)
            a.out[l][p] = Rgb(acc[l][0], acc[l][1], acc[l][2]) + scalingPart(t, *a.lights[l], p);
    }
}

#endif  // ENVY_PRT_X86

using RangeFn = void (*)(const KernelArgs&, size_t, size_t);

#define ENVY_PICK(fn, layers) \
    ((layers) == 1 ? &fn<1> : (layers) == 2 ? &fn<2> : (layers) == 3 ? &fn<3> : &fn<4>)

RangeFn pick(Kernel k, bool perChannel, size_t layers) {
    switch (k) {
#ifdef ENVY_PRT_X86
        case Kernel::Avx512:
            return perChannel ? ENVY_PICK(channelAvx512, layers) : ENVY_PICK(sharedAvx512, layers);
        case Kernel::Avx2:
            return perChannel ? ENVY_PICK(channelAvx2, layers) : ENVY_PICK(sharedAvx2, layers);
#endif
        default:
            return perChannel ? ENVY_PICK(channelScalar, layers) : ENVY_PICK(sharedScalar, layers);
    }
}

}  // namespace

bool cpuHasAvx2() {
#ifdef ENVY_PRT_X86
    static const bool yes =
        __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("f16c");
    return yes;
#else
    return false;
#endif
}

bool cpuHasAvx512() {
#ifdef ENVY_PRT_X86
    static const bool yes = cpuHasAvx2() && __builtin_cpu_supports("avx512f");
    return yes;
#else
    return false;
#endif
}

bool usesPairTable(Kernel kernel, const CompressedTransport& transport, size_t layers) {
#ifdef ENVY_PRT_X86
    return kernel == Kernel::Avx512 && !transport.perChannel() && layers == 2;
#else
    (void)kernel, (void)transport, (void)layers;
    return false;
#endif
}

std::vector<float> pairTable(const WaveletLight& a, const WaveletLight& b) {
    std::vector<float> out(8 * a.size());
    for (size_t k = 0; k < a.size(); ++k)
        for (int c = 0; c < 3; ++c) {
            out[8 * k + size_t(c)] = a.channel(c)[k];
            out[8 * k + 4 + size_t(c)] = b.channel(c)[k];
        }
    return out;
}

void relightRange(Kernel kernel, const KernelArgs& args, size_t p0, size_t p1) {
#ifdef ENVY_PRT_X86
    if (args.pairs && usesPairTable(kernel, *args.transport, args.layers)) return sharedAvx512Pair(args, p0, p1);
#endif
    pick(kernel, args.transport->perChannel(), args.layers)(args, p0, p1);
}

}  // namespace envy::prt_detail
