// The compressor behind compress() / compressMany() (compressed_transport.h): one streamed
// pass over the transport rows, each Haar-transformed once and ranked for every setting.
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "core/prt/compressed_transport.h"
#include "core/prt/haar.h"
#include "core/prt/half.h"
#include "core/util/error.h"

namespace envy {

namespace {

struct AlignedFree {
    void operator()(std::byte* p) const { std::free(p); }
};
using AlignedBytes = std::unique_ptr<std::byte[], AlignedFree>;

// What an in-memory CompressedTransport keeps alive.
struct OwnedStorage {
    AlignedBytes terms;
    size_t termBytes = 0;
    std::vector<uint64_t> offsets;
    std::vector<float> scales, scaling;
};

AlignedBytes alignedBytes(size_t n) {
    const size_t rounded = std::max<size_t>(64, (n + 63) / 64 * 64);
    auto* p = static_cast<std::byte*>(std::aligned_alloc(64, rounded));
    if (!p) throw std::bad_alloc();
    std::memset(p, 0, rounded);
    return AlignedBytes(p);
}

uint32_t roundUp(uint32_t v, uint32_t step) { return (v + step - 1) / step * step; }

// Power-of-two scale with max |v| / scale ∈ [2¹³, 2¹⁴): dividing by it is exact, so the
// only error is the f16 rounding itself (|err| ≤ 2⁻¹¹|v|, or 2⁻²⁵·scale if subnormal).
float listScale(float maxAbs) {
    if (!(maxAbs > 0) || !std::isfinite(maxAbs)) return 0;
    int e;
    std::frexp(maxAbs, &e);  // maxAbs = m·2^e, m ∈ [½, 1)
    return std::ldexp(1.0f, e - 14);
}

// Indices of the `count` largest positive importances, in ascending index order.
void selectTop(const std::vector<float>& importance, uint32_t count, std::vector<float>& tmp,
               std::vector<uint32_t>& out) {
    out.clear();
    tmp.clear();
    for (float v : importance)
        if (v > 0) tmp.push_back(v);
    if (tmp.size() <= count) {
        for (uint32_t k = 0; k < importance.size(); ++k)
            if (importance[k] > 0) out.push_back(k);
        return;
    }
    if (count == 0) return;
    std::nth_element(tmp.begin(), tmp.begin() + (count - 1), tmp.end(), std::greater<float>());
    const float t = tmp[count - 1];
    uint32_t greater = 0;
    for (float v : tmp) greater += v > t;
    uint32_t ties = count - greater;  // equal to the threshold: the first ones by index win
    for (uint32_t k = 0; k < importance.size(); ++k) {
        const float v = importance[k];
        if (v > t || (v == t && ties > 0 && ties--)) out.push_back(k);
    }
}

struct Workspace {
    std::vector<Rgb> wave;
    std::vector<float> importance, tmp;
    std::vector<uint32_t> picked;
};

// Accumulates the compressed lists of one setting, pixel by pixel, in fixed-capacity slots,
// then selects (TermBudget::Image) and packs them contiguously.
class Builder {
public:
    Builder(const CompressionSettings& s, int n, size_t pixels) : s_(s), n_(n), pixels_(pixels) {
        const uint32_t details = uint32_t(6 * n * n - 6);
        lists_ = s.rgb == RgbMode::PerChannel ? 3 : 1;
        step_ = lists_ == 3 ? CompressedTransport::kChannelStep : CompressedTransport::kSharedStep;
        termBytes_ = lists_ == 3 ? 4 : 8;
        keep_ = std::min<uint32_t>(uint32_t(s.terms - 6), details);
        // An image budget lets a pixel take up to 4× its share: measured on real scenes, the
        // most detailed pixel of an image needs < 3× the mean (docs/prt.md).
        capacity_ = s.budget == TermBudget::Image ? std::min(details, 4 * keep_) : keep_;
        slots_ = alignedBytes(pixels * lists_ * capacity_ * termBytes_);
        counts_.assign(pixels * lists_, 0);
        scales_.assign(pixels * lists_, 0);
        scaling_.assign(pixels * 18, 0);
    }

    void addRow(uint32_t p, Workspace& ws) {
        const std::vector<Rgb>& w = ws.wave;
        const uint32_t face = uint32_t(n_ * n_);
        for (uint32_t f = 0; f < 6; ++f)
            for (int c = 0; c < 3; ++c) scaling_[(size_t(p) * 6 + f) * 3 + c] = w[f * face][c];
        for (uint32_t l = 0; l < lists_; ++l) {
            rankTerms(w, int(l), ws.importance);
            selectTop(ws.importance, capacity_, ws.tmp, ws.picked);
            const size_t list = size_t(p) * lists_ + l;
            float maxAbs = 0;
            for (uint32_t k : ws.picked)
                maxAbs = std::max(
                    maxAbs, lists_ == 3 ? std::abs(w[k][int(l)])
                                        : std::max({std::abs(w[k].r), std::abs(w[k].g), std::abs(w[k].b)}));
            const float scale = listScale(maxAbs);
            scales_[list] = scale;
            if (scale == 0) continue;  // nothing to keep (e.g. a pixel that sees no light)
            const float inv = 1.0f / scale;
            std::byte* slot = slots_.get() + list * capacity_ * termBytes_;
            if (lists_ == 1) {
                auto* t = reinterpret_cast<uint64_t*>(slot);
                for (uint32_t k : ws.picked)
                    *t++ = uint64_t(floatToHalf(w[k].r * inv)) | uint64_t(floatToHalf(w[k].g * inv)) << 16 |
                           uint64_t(floatToHalf(w[k].b * inv)) << 32 | uint64_t(k) << 48;
            } else {
                auto* t = reinterpret_cast<uint32_t*>(slot);
                for (uint32_t k : ws.picked) *t++ = uint32_t(floatToHalf(w[k][int(l)] * inv)) | k << 16;
            }
            counts_[list] = uint32_t(ws.picked.size());
        }
    }

    CompressedTransport finish(int width, int height, uint64_t key) {
        // Per list: which candidates stay. PerPixel: all of them (already the K largest).
        std::vector<uint32_t> take(counts_.size(), 0);
        if (s_.budget == TermBudget::Image)
            for (uint32_t g = 0; g < lists_; ++g) selectImageBudget(g, take);
        auto st = std::make_shared<OwnedStorage>();
        st->offsets.resize(counts_.size() + 1);
        st->offsets[0] = 0;
        std::vector<uint32_t> kept = counts_;
        if (s_.budget == TermBudget::Image)
            tbb::parallel_for(tbb::blocked_range<size_t>(0, kept.size(), 1024), [&](const auto& r) {
                for (size_t l = r.begin(); l < r.end(); ++l) kept[l] = keptCount(l, take[l]);
            });
        for (size_t l = 0; l < counts_.size(); ++l)
            st->offsets[l + 1] = st->offsets[l] + roundUp(kept[l], step_);
        st->termBytes = st->offsets.back() * termBytes_;
        st->terms = alignedBytes(st->termBytes);  // zero: the padding is index 0, value 0
        tbb::parallel_for(tbb::blocked_range<size_t>(0, counts_.size(), 1024), [&](const auto& r) {
            for (size_t l = r.begin(); l < r.end(); ++l) {
                const std::byte* src = slots_.get() + l * capacity_ * termBytes_;
                std::byte* dst = st->terms.get() + st->offsets[l] * termBytes_;
                if (s_.budget == TermBudget::PerPixel) {
                    std::memcpy(dst, src, size_t(counts_[l]) * termBytes_);
                    continue;
                }
                uint32_t ties = take[l];
                for (uint32_t q = 0; q < counts_[l]; ++q) {
                    const float v = storedImportance(l, q);
                    if (v > threshold_[l % lists_] || (v == threshold_[l % lists_] && ties > 0 && ties--)) {
                        std::memcpy(dst, src + size_t(q) * termBytes_, termBytes_);
                        dst += termBytes_;
                    }
                }
            }
        });
        slots_.reset();
        st->scales = std::move(scales_);
        st->scaling = std::move(scaling_);
        CompressedTransport::View v;
        v.width = width;
        v.height = height;
        v.lightFaceRes = n_;
        v.sourceKey = key;
        v.settings = s_;
        v.offsets = st->offsets;
        v.scales = st->scales;
        v.scaling = st->scaling;
        v.terms = std::span<const std::byte>(st->terms.get(), st->termBytes);
        return CompressedTransport(v, st);
    }

private:
    float areaWeight(uint32_t k) const {
        if (s_.selection != TermSelection::AreaWeighted) return 1;
        const uint32_t f = k % uint32_t(n_ * n_);
        const float side = float(haar::supportSide(int(f % uint32_t(n_)), int(f / uint32_t(n_)), n_));
        return side * side;
    }

    float rank(const Rgb& c, int channel) const {
        if (lists_ == 3) return std::abs(c[channel]);
        if (s_.rgb == RgbMode::Luminance) return std::abs(luminance(c));
        return std::max({std::abs(c.r), std::abs(c.g), std::abs(c.b)});
    }

    // §4 of Ng et al.: rank the details; the six scaling coefficients are stored apart (0 here).
    void rankTerms(const std::vector<Rgb>& w, int channel, std::vector<float>& imp) const {
        imp.resize(w.size());
        for (size_t k = 0; k < w.size(); ++k) imp[k] = rank(w[k], channel) * areaWeight(uint32_t(k));
        const size_t face = size_t(n_) * size_t(n_);
        for (size_t f = 0; f < 6; ++f) imp[f * face] = 0;
    }

    // Importance of stored candidate q of list l, from its dequantised value: the scale is a
    // power of two, so the order across pixels is that of the f16 values times their scales.
    float storedImportance(size_t l, uint32_t q) const {
        const std::byte* slot = slots_.get() + l * capacity_ * termBytes_;
        const float s = scales_[l];
        if (lists_ == 1) {
            uint64_t w;
            std::memcpy(&w, slot + size_t(q) * 8, 8);
            const Rgb v(halfToFloat(uint16_t(w)), halfToFloat(uint16_t(w >> 16)),
                        halfToFloat(uint16_t(w >> 32)));
            return rank(v * s, 0) * areaWeight(uint32_t(w >> 48));
        }
        uint32_t w;
        std::memcpy(&w, slot + size_t(q) * 4, 4);
        return std::abs(halfToFloat(uint16_t(w)) * s) * areaWeight(w >> 16);
    }

    uint32_t keptCount(size_t l, uint32_t ties) const {
        uint32_t n = 0;
        const float t = threshold_[l % lists_];
        for (uint32_t q = 0; q < counts_[l]; ++q) {
            const float v = storedImportance(l, q);
            n += v > t || (v == t && ties > 0 && ties--);
        }
        return n;
    }

    // TermBudget::Image: the (K − 6)·pixels largest candidates of group g (channel g for
    // PerChannel) over the whole image, by an exact radix select on the importance bits
    // (non-negative floats order like their bit patterns). Ties at the threshold go to the
    // first pixels; take[l] says how many ties list l may keep.
    void selectImageBudget(uint32_t g, std::vector<uint32_t>& take) {
        const uint64_t budget = uint64_t(keep_) * pixels_;
        const size_t lists = counts_.size();
        auto histogram = [&](auto&& bucketOf) {
            tbb::combinable<std::vector<uint64_t>> local([] { return std::vector<uint64_t>(65536, 0); });
            tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels_, 256), [&](const auto& r) {
                std::vector<uint64_t>& h = local.local();
                for (size_t p = r.begin(); p < r.end(); ++p) {
                    const size_t l = p * lists_ + g;
                    for (uint32_t q = 0; q < counts_[l]; ++q) {
                        const int b = bucketOf(std::bit_cast<uint32_t>(storedImportance(l, q)));
                        if (b >= 0) ++h[size_t(b)];
                    }
                }
            });
            std::vector<uint64_t> h(65536, 0);
            local.combine_each([&](const std::vector<uint64_t>& x) {
                for (size_t i = 0; i < h.size(); ++i) h[i] += x[i];
            });
            return h;
        };
        // Walks buckets from the top until `need` is reached: the bucket, and what lies above.
        auto crossing = [](const std::vector<uint64_t>& h, uint64_t need, uint64_t* above) {
            uint64_t acc = 0;
            for (int b = 65535; b >= 0; --b) {
                if (acc + h[size_t(b)] >= need) {
                    *above = acc;
                    return b;
                }
                acc += h[size_t(b)];
            }
            *above = acc;
            return -1;
        };
        const std::vector<uint64_t> high = histogram([](uint32_t bits) { return int(bits >> 16); });
        uint64_t aboveHigh = 0;
        const int hb = crossing(high, budget, &aboveHigh);
        threshold_[g] = -1;  // fewer candidates than the budget: keep every one
        if (hb < 0 || budget == 0) {
            if (budget == 0) threshold_[g] = INFINITY;
            for (size_t l = g; l < lists; l += lists_) take[l] = 0;
            return;
        }
        const std::vector<uint64_t> low =
            histogram([hb](uint32_t bits) { return int(bits >> 16) == hb ? int(bits & 0xFFFF) : -1; });
        uint64_t aboveLow = 0;
        const int lb = crossing(low, budget - aboveHigh, &aboveLow);
        threshold_[g] = std::bit_cast<float>((uint32_t(hb) << 16) | uint32_t(lb));
        uint64_t ties = budget - aboveHigh - aboveLow;  // ≥ 1 candidates equal to the threshold
        tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels_, 256), [&](const auto& r) {
            for (size_t p = r.begin(); p < r.end(); ++p) {
                const size_t l = p * lists_ + g;
                uint32_t equal = 0;
                for (uint32_t q = 0; q < counts_[l]; ++q) equal += storedImportance(l, q) == threshold_[g];
                take[l] = equal;
            }
        });
        for (size_t l = g; l < lists; l += lists_) {
            take[l] = uint32_t(std::min<uint64_t>(take[l], ties));
            ties -= take[l];
        }
    }

    CompressionSettings s_;
    int n_;
    size_t pixels_;
    uint32_t lists_, step_, termBytes_, keep_, capacity_;
    float threshold_[3] = {-1, -1, -1};
    AlignedBytes slots_;
    std::vector<uint32_t> counts_;
    std::vector<float> scales_, scaling_;
};

}  // namespace

std::vector<CompressedTransport> compressMany(const TransportSource& source,
                                              std::span<const CompressionSettings> settings,
                                              ProgressFn progress) {
    const int n = source.lightFaceRes();
    if (!haar::isPowerOfTwo(n))
        throw Error("prt",
                    "light face resolution " + std::to_string(n) + " is not a power of two (Haar wavelets)");
    if (source.texelCount() > 65536)
        throw Error("prt",
                    "light face resolution " + std::to_string(n) +
                        " is too large: wavelet indices are u16, so 6·N² must be at most 65536 (N ≤ 64)");
    for (const auto& s : settings) s.validate();
    const size_t pixels = source.pixelCount();
    const size_t texels = source.texelCount();
    std::vector<Builder> builders;
    builders.reserve(settings.size());
    for (const auto& s : settings) builders.emplace_back(s, n, pixels);

    source.forEachBlock(
        [&](uint32_t first, uint32_t count, std::span<const Rgb> rows) {
            tbb::parallel_for(tbb::blocked_range<uint32_t>(0, count, 4), [&](const auto& r) {
                thread_local Workspace ws;
                for (uint32_t q = r.begin(); q < r.end(); ++q) {
                    ws.wave.assign(rows.begin() + ptrdiff_t(size_t(q) * texels),
                                   rows.begin() + ptrdiff_t(size_t(q + 1) * texels));
                    haar::forwardCube(std::span<Rgb>(ws.wave), n);
                    for (auto& b : builders) b.addRow(first + q, ws);
                }
            });
        },
        progress);

    std::vector<CompressedTransport> out;
    out.reserve(builders.size());
    for (auto& b : builders) out.push_back(b.finish(source.width(), source.height(), source.key()));
    return out;
}

CompressedTransport compress(const TransportSource& source, const CompressionSettings& settings,
                             ProgressFn progress) {
    return std::move(
        compressMany(source, std::span<const CompressionSettings>(&settings, 1), std::move(progress))[0]);
}

}  // namespace envy
