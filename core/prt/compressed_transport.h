#pragma once
/// \file The wavelet-compressed transport of a scene (Ng et al. 2003), laid out for the
/// sparse relighting multiply.
///
/// Each pixel's transport row T_p (RGB, texel solid angles already folded in, so
/// B_p = Σ_j T_p[j]·L_j) is Haar-transformed face by face (core/prt/haar.h). Then:
///
/// - the six face scaling coefficients are kept exactly, as float32 — a constant map has
///   only those six light coefficients, so it relights exactly whatever K is;
/// - of the 6·N² − 6 details, the K − 6 with the largest importance are kept — per pixel, or
///   (TermBudget::Image) (K − 6)·pixels over the whole image, above one threshold —
///   quantised to f16 relative to a per-list power-of-two scale (max |value| ↦ [2¹³, 2¹⁴),
///   so the f16 normal range spans 2²⁷ below the largest term), sorted by index, and padded
///   with zero terms to a multiple of the kernels' step.
///
/// Term layouts (little-endian), chosen so one load feeds the SIMD kernels:
///
///     shared index set (RgbMode::Luminance / MaxChannel)      8 bytes per term
///       bits  0–15 f16 red · 16–31 f16 green · 32–47 f16 blue · 48–63 u16 index
///     per channel (RgbMode::PerChannel), three lists per pixel  4 bytes per term
///       bits  0–15 f16 value · 16–31 u16 index
///
/// A list l (pixel p, or pixel p channel c = 3p + c) owns terms [offsets[l], offsets[l+1]).
/// Indices are cube coefficient indices (f·N² + j·N + i), so 6·N² ≤ 65,536: N ≤ 64 for
/// power-of-two faces, which covers the paper's 6×64² light.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/transport/transport_source.h"
#include "core/util/math.h"
#include "core/util/progress.h"

namespace envy {

/// How the three colour channels share wavelet terms.
enum class RgbMode : uint8_t {
    Luminance = 0,   ///< one index set per pixel, chosen by |luminance| of the RGB coefficient
    MaxChannel = 1,  ///< one index set per pixel, chosen by max(|r|, |g|, |b|)
    PerChannel = 2,  ///< K terms per channel, each channel choosing its own indices
};

/// Where the K-term budget applies.
enum class TermBudget : uint8_t {
    PerPixel = 0,  ///< every pixel keeps its own K largest terms (Ng et al.'s per-row approximation)
    Image = 1,     ///< K·pixels terms for the whole image: one importance threshold for all
                   ///< pixels, so detailed pixels get more terms and smooth ones fewer (same
                   ///< bytes and relight time; docs/prt.md has the measured errors)
};

/// How terms are ranked before the K largest are kept.
enum class TermSelection : uint8_t {
    Magnitude = 0,     ///< |coefficient| (Ng et al.'s default non-linear approximation)
    AreaWeighted = 1,  ///< |coefficient| × area of the wavelet's support (favours coarse terms)
};

/// Compression settings; part of the cache key.
struct CompressionSettings {
    /// Terms per pixel (per channel for PerChannel), counting the six scaling coefficients;
    /// with TermBudget::Image the mean per pixel.
    int terms = 500;
    TermSelection selection = TermSelection::Magnitude;
    RgbMode rgb = RgbMode::MaxChannel;      // docs/prt.md: measured against Luminance and PerChannel
    TermBudget budget = TermBudget::Image;  // docs/prt.md: measured against PerPixel

    /// Throws envy::Error("prt", …) for terms < 6.
    void validate() const;
    /// Stable digest of every field, for cache keys.
    uint64_t hash() const;
    /// e.g. "terms=500 selection=magnitude rgb=max-channel budget=image".
    std::string describe() const;
    bool operator==(const CompressionSettings&) const = default;
};

const char* toString(RgbMode m);
const char* toString(TermSelection s);
const char* toString(TermBudget b);

/// One dequantised wavelet term of a pixel row (for tests and error analysis).
struct SparseTerm {
    uint32_t index;
    Rgb value;
};

/// A compressed transport: immutable, cheap to share, possibly backed by a memory-mapped
/// cache file (core/prt/prt_cache.h).
class CompressedTransport {
public:
    /// Term-count multiple of a list: zero terms pad every list to it so kernels need no tail.
    static constexpr uint32_t kSharedStep = 8;
    static constexpr uint32_t kChannelStep = 16;

    /// Raw arrays a compressed transport is made of; spans must outlive the object
    /// through \p keepAlive.
    struct View {
        int width = 0, height = 0, lightFaceRes = 0;
        uint64_t sourceKey = 0;
        CompressionSettings settings;
        std::span<const uint64_t> offsets;  ///< lists + 1 term offsets
        std::span<const float> scales;      ///< per list: value = f16 · scale
        std::span<const float> scaling;     ///< per pixel 6 faces × RGB, exact
        std::span<const std::byte> terms;   ///< 64-byte aligned term array
    };

    CompressedTransport() = default;
    CompressedTransport(const View& view, std::shared_ptr<const void> keepAlive);

    bool empty() const { return v_.terms.empty() && v_.offsets.empty(); }
    int width() const { return v_.width; }
    int height() const { return v_.height; }
    int lightFaceRes() const { return v_.lightFaceRes; }
    size_t pixelCount() const { return size_t(v_.width) * size_t(v_.height); }
    size_t texelCount() const { return 6 * size_t(v_.lightFaceRes) * size_t(v_.lightFaceRes); }
    uint64_t sourceKey() const { return v_.sourceKey; }
    const CompressionSettings& settings() const { return v_.settings; }
    const View& view() const { return v_; }

    /// Lists: one per pixel, or three (R, G, B) for PerChannel.
    size_t listCount() const { return v_.offsets.empty() ? 0 : v_.offsets.size() - 1; }
    bool perChannel() const { return v_.settings.rgb == RgbMode::PerChannel; }
    size_t termBytes() const { return perChannel() ? 4 : 8; }
    /// Stored terms (padding included) over all lists.
    uint64_t termCount() const { return v_.offsets.empty() ? 0 : v_.offsets.back(); }
    /// Bytes a relight reads: terms, offsets, scales and scaling coefficients.
    size_t bytesPerRelight() const;

    const uint64_t* sharedTerms() const { return reinterpret_cast<const uint64_t*>(v_.terms.data()); }
    const uint32_t* channelTerms() const { return reinterpret_cast<const uint32_t*>(v_.terms.data()); }

    /// Dequantised wavelet row of pixel \p p: the six scaling terms first, then the kept
    /// details in index order, padding dropped (PerChannel merges the three lists).
    std::vector<SparseTerm> decodeRow(uint32_t p) const;

private:
    View v_;
    std::shared_ptr<const void> keep_;
};

/// Compresses \p source (one streamed pass). Throws envy::Error for a light resolution that
/// is not a power of two or too large for u16 indices; envy::Cancelled when \p progress
/// returns false.
CompressedTransport compress(const TransportSource& source, const CompressionSettings& settings,
                             ProgressFn progress = {});

/// Several compressions of \p source in one pass over it (each row is transformed once):
/// the benchmark's error-vs-terms and RGB-mode studies.
std::vector<CompressedTransport> compressMany(const TransportSource& source,
                                              std::span<const CompressionSettings> settings,
                                              ProgressFn progress = {});

}  // namespace envy
