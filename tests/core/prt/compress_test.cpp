// Tests of core/prt/compressed_transport.cpp and half.h: f16 conversion against the CPU's
// F16C, term selection against a brute-force sort, the quantisation bound, exactness when
// every term is kept, error falling with K, and the errors users can cause.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "core/prt/compressed_transport.h"
#include "core/prt/dense_render.h"
#include "core/prt/haar.h"
#include "core/prt/half.h"
#include "core/prt/relight.h"
#include "prt_test_util.h"

#if defined(__F16C__)
#include <immintrin.h>
#endif

namespace envy {
namespace {

TEST(Half, EveryHalfRoundTripsExactly) {
    for (uint32_t h = 0; h < 65536; ++h) {
        const float f = halfToFloat(uint16_t(h));
        if (std::isnan(f)) continue;
        ASSERT_EQ(floatToHalf(f), uint16_t(h)) << std::hex << h;
    }
    EXPECT_EQ(halfToFloat(0x3C00), 1.0f);
    EXPECT_EQ(halfToFloat(0x0001), std::ldexp(1.0f, -24));
    EXPECT_EQ(halfToFloat(0x7BFF), 65504.0f);
    EXPECT_EQ(floatToHalf(1e6f), 0x7C00);
}

#if defined(__F16C__)
TEST(Half, RoundingMatchesF16C) {
    std::mt19937 rng(3);
    std::uniform_int_distribution<uint32_t> bits;
    for (int i = 0; i < 2000000; ++i) {
        uint32_t b = bits(rng);
        // Bias towards the interesting range (subnormal half … overflow).
        if (i % 2) b = (b & 0x807FFFFFu) | ((100u + b % 45u) << 23);
        const float f = std::bit_cast<float>(b);
        if (std::isnan(f)) continue;
        ASSERT_EQ(floatToHalf(f), _cvtss_sh(f, _MM_FROUND_TO_NEAREST_INT)) << f;
    }
}
#endif

CompressionSettings withTerms(int k, RgbMode rgb = RgbMode::MaxChannel,
                              TermSelection sel = TermSelection::Magnitude,
                              TermBudget budget = TermBudget::PerPixel) {
    CompressionSettings s;
    s.terms = k;
    s.rgb = rgb;
    s.selection = sel;
    s.budget = budget;
    return s;
}

// ‖T − T̂‖²_F over the image (= in the wavelet domain, by Parseval).
double frobeniusError(const TransportSource& t, const CompressedTransport& c);

std::vector<Rgb> waveletRow(const TransportSource& t, uint32_t p) {
    std::vector<Rgb> row(t.texelCount());
    t.readRow(p, row);
    haar::forwardCube(std::span<Rgb>(row), t.lightFaceRes());
    return row;
}

TEST(Compress, KeepsTheLargestTermsWithinTheF16Bound) {
    const int n = 8;
    auto t = test::lobeTransport(4, 3, n);
    const int k = 40;
    const CompressedTransport c = compress(*t, withTerms(k));
    EXPECT_EQ(c.listCount(), 12u);
    EXPECT_EQ(c.termBytes(), 8u);
    for (uint32_t p = 0; p < 12; ++p) {
        const std::vector<Rgb> w = waveletRow(*t, p);
        // Brute force: rank all details by max |channel|.
        std::vector<std::pair<float, uint32_t>> rank;
        for (uint32_t i = 0; i < w.size(); ++i)
            if (!haar::isScaling(i, n))
                rank.push_back({std::max({std::abs(w[i].r), std::abs(w[i].g), std::abs(w[i].b)}), i});
        std::sort(rank.begin(), rank.end(), [](auto a, auto b) { return a.first > b.first; });
        std::vector<float> wantMag;
        for (int i = 0; i < k - 6; ++i) wantMag.push_back(rank[size_t(i)].first);

        const std::vector<SparseTerm> row = c.decodeRow(p);
        ASSERT_EQ(row.size(), size_t(k));
        std::vector<uint32_t> got;
        for (size_t i = 0; i < row.size(); ++i) {
            const SparseTerm& s = row[i];
            const Rgb& exact = w[s.index];
            if (i < 6) {  // scaling coefficients: exact float32
                EXPECT_EQ(s.index, uint32_t(i * n * n));
                EXPECT_EQ(s.value, exact);
                continue;
            }
            got.push_back(s.index);
            const float scale = c.view().scales[p];
            for (int ch = 0; ch < 3; ++ch)
                EXPECT_LE(std::abs(s.value[ch] - exact[ch]),
                          kHalfUnitRoundoff * std::abs(exact[ch]) + kHalfSubnormalBound * scale)
                    << "pixel " << p << " index " << s.index;
        }
        // The K − 6 largest, ties broken either way; in index order.
        std::vector<float> keptMag;
        for (uint32_t idx : got)
            keptMag.push_back(std::max({std::abs(w[idx].r), std::abs(w[idx].g), std::abs(w[idx].b)}));
        std::sort(keptMag.begin(), keptMag.end(), std::greater<float>());
        EXPECT_EQ(keptMag, wantMag) << "pixel " << p;
        EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
        // Lists are padded to the kernel step; the padding is index 0 / value 0.
        EXPECT_EQ((c.view().offsets[p + 1] - c.view().offsets[p]) % CompressedTransport::kSharedStep, 0u);
    }
}

TEST(Compress, PerChannelListsChooseTheirOwnIndices) {
    const int n = 4;
    auto t = test::lobeTransport(3, 2, n, 4);
    const int k = 20;
    const CompressedTransport c = compress(*t, withTerms(k, RgbMode::PerChannel));
    EXPECT_EQ(c.listCount(), 18u);
    EXPECT_EQ(c.termBytes(), 4u);
    for (uint32_t p = 0; p < 6; ++p) {
        const std::vector<Rgb> w = waveletRow(*t, p);
        for (int ch = 0; ch < 3; ++ch) {
            std::vector<std::pair<float, uint32_t>> rank;
            for (uint32_t i = 0; i < w.size(); ++i)
                if (!haar::isScaling(i, n)) rank.push_back({std::abs(w[i][ch]), i});
            std::sort(rank.begin(), rank.end(), [](auto a, auto b) { return a.first > b.first; });
            const size_t list = size_t(p) * 3 + size_t(ch);
            std::vector<uint32_t> got;
            for (uint64_t q = c.view().offsets[list]; q < c.view().offsets[list + 1]; ++q) {
                const uint32_t idx = c.channelTerms()[q] >> 16;
                if (!haar::isScaling(idx, n)) got.push_back(idx);
            }
            // The K − 6 largest (ties may be broken either way): same count, and the kept
            // magnitudes are exactly the top of the brute-force ranking.
            ASSERT_EQ(got.size(), size_t(k - 6));
            std::vector<float> keptMag, wantMag;
            for (uint32_t idx : got) keptMag.push_back(std::abs(w[idx][ch]));
            for (int i = 0; i < k - 6; ++i) wantMag.push_back(rank[size_t(i)].first);
            std::sort(keptMag.begin(), keptMag.end(), std::greater<float>());
            EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
            EXPECT_EQ(keptMag, wantMag) << "pixel " << p << " channel " << ch;
        }
    }
}

TEST(Compress, AreaWeightingFavoursCoarseTerms) {
    const int n = 16;
    auto t = test::lobeTransport(4, 4, n, 9);
    const auto mag = compress(*t, withTerms(60));
    const auto area = compress(*t, withTerms(60, RgbMode::MaxChannel, TermSelection::AreaWeighted));
    auto meanSide = [&](const CompressedTransport& c) {
        double s = 0;
        int count = 0;
        for (uint32_t p = 0; p < 16; ++p)
            for (const SparseTerm& term : c.decodeRow(p)) {
                const uint32_t k = term.index % uint32_t(n * n);
                s += haar::supportSide(int(k % uint32_t(n)), int(k / uint32_t(n)), n);
                ++count;
            }
        return s / count;
    };
    EXPECT_GT(meanSide(area), 1.2 * meanSide(mag));
}

TEST(Compress, KeepingEveryTermReproducesTheExactRender) {
    const int n = 8;
    auto t = test::lobeTransport(6, 5, n);
    const CubeMap sky = test::skyMap(n);
    const std::vector<DVec3> exact = test::bruteForce(*t, sky);
    for (RgbMode mode : {RgbMode::Luminance, RgbMode::MaxChannel, RgbMode::PerChannel}) {
        const CompressedTransport c = compress(*t, withTerms(6 * n * n, mode));
        const ImageRgb img = relight(c, WaveletLight(sky), Kernel::Scalar);
        // f16 rounding only (2⁻¹¹ relative per term).
        EXPECT_LT(test::relError(img, exact), 1e-3) << toString(mode);
        // Per pixel, within the sum of the per-term f16 bounds.
        const WaveletLight wl(sky);
        for (uint32_t p = 0; p < t->pixelCount(); ++p) {
            const std::vector<Rgb> w = waveletRow(*t, p);
            for (int ch = 0; ch < 3; ++ch) {
                double bound = 1e-6 * std::abs(exact[p][ch]);
                for (size_t k = 0; k < w.size(); ++k)
                    bound += kHalfUnitRoundoff * std::abs(w[k][ch] * wl.coefficient(k)[ch]);
                EXPECT_NEAR(img.pixels[p][ch], exact[p][ch], bound + 1e-7) << "pixel " << p;
            }
        }
    }
}

TEST(Compress, ConstantMapIsExactAtAnyTermCount) {
    const int n = 8;
    auto t = test::lobeTransport(5, 4, n);
    const CubeMap grey(n, Rgb(0.7f, 1.3f, 2.0f));
    const std::vector<DVec3> exact = test::bruteForce(*t, grey);
    for (int k : {6, 10, 50}) {
        const ImageRgb img = relight(compress(*t, withTerms(k)), grey, Kernel::Scalar);
        EXPECT_LT(test::relError(img, exact), 2e-6) << "K=" << k;
    }
}

TEST(Compress, ErrorFallsAsTermsGrow) {
    const int n = 16;
    auto t = test::lobeTransport(8, 8, n, 21);
    const CubeMap sky = test::skyMap(n);
    const std::vector<DVec3> exact = test::bruteForce(*t, sky);
    const std::vector<int> ks = {6, 12, 25, 50, 100, 200, 400, 800, 1536};
    for (TermBudget budget : {TermBudget::PerPixel, TermBudget::Image}) {
        std::vector<CompressionSettings> settings;
        for (int k : ks)
            settings.push_back(withTerms(k, RgbMode::MaxChannel, TermSelection::Magnitude, budget));
        const std::vector<CompressedTransport> cs = compressMany(*t, settings);
        ASSERT_EQ(cs.size(), ks.size());
        // The transport's own approximation error (Frobenius) cannot grow when terms are
        // added; the image error on a sky falls too (strictly until every term is kept).
        double prevT = INFINITY, prevImg = INFINITY;
        for (size_t i = 0; i < cs.size(); ++i) {
            const double errT = frobeniusError(*t, cs[i]);
            const double errImg = test::relError(relight(cs[i], sky, Kernel::Scalar), exact);
            EXPECT_LE(errT, prevT) << "K=" << ks[i] << " " << toString(budget);
            if (errT < prevT) EXPECT_LT(errImg, prevImg) << "K=" << ks[i] << " " << toString(budget);
            prevT = errT;
            prevImg = errImg;
        }
        EXPECT_LT(prevImg, 1e-3);
    }
}

double frobeniusError(const TransportSource& t, const CompressedTransport& c) {
    double err = 0;
    for (uint32_t p = 0; p < t.pixelCount(); ++p) {
        std::vector<Rgb> w = waveletRow(t, p);
        for (const SparseTerm& s : c.decodeRow(p)) w[s.index] -= s.value;
        for (const Rgb& v : w) err += double(glm::dot(v, v));
    }
    return err;
}

TEST(Compress, ImageBudgetKeepsTheLargestTermsOfTheWholeImage) {
    const int n = 8;
    auto t = test::lobeTransport(6, 5, n, 33);
    const int k = 30;
    const CompressedTransport c =
        compress(*t, withTerms(k, RgbMode::MaxChannel, TermSelection::Magnitude, TermBudget::Image));
    // Brute force over every detail of every pixel.
    std::vector<float> all;
    std::vector<std::vector<Rgb>> rows;
    for (uint32_t p = 0; p < t->pixelCount(); ++p) {
        rows.push_back(waveletRow(*t, p));
        for (uint32_t i = 0; i < rows.back().size(); ++i)
            if (!haar::isScaling(i, n))
                all.push_back(std::max(
                    {std::abs(rows.back()[i].r), std::abs(rows.back()[i].g), std::abs(rows.back()[i].b)}));
    }
    const size_t budget = size_t(k - 6) * t->pixelCount();
    std::sort(all.begin(), all.end(), std::greater<float>());
    const float thr = all[budget - 1];
    size_t kept = 0;
    uint32_t fewest = UINT32_MAX, most = 0;
    for (uint32_t p = 0; p < t->pixelCount(); ++p) {
        std::vector<bool> in(rows[p].size(), false);
        const std::vector<SparseTerm> row = c.decodeRow(p);
        for (size_t i = 6; i < row.size(); ++i) in[row[i].index] = true;
        const uint32_t count = uint32_t(row.size() - 6);
        fewest = std::min(fewest, count);
        most = std::max(most, count);
        kept += count;
        ASSERT_LE(count, 4u * uint32_t(k - 6));
        for (uint32_t i = 0; i < rows[p].size(); ++i) {
            if (haar::isScaling(i, n)) continue;
            const Rgb& v = rows[p][i];
            const float m = std::max({std::abs(v.r), std::abs(v.g), std::abs(v.b)});
            // Ranked on f16-rounded values: only near-ties at the threshold may swap.
            if (in[i])
                EXPECT_GE(m, thr * (1 - 1.0f / 1024)) << "pixel " << p << " index " << i;
            else
                EXPECT_LE(m, thr * (1 + 1.0f / 1024)) << "pixel " << p << " index " << i;
        }
    }
    EXPECT_EQ(kept, budget);
    EXPECT_GT(most, 2 * fewest);  // detailed pixels take more than smooth ones
}

TEST(Compress, ImageBudgetIsFrobeniusOptimalPerChannel) {
    // One threshold for the image minimises Σ_p ‖T_p − T̂_p‖² for a given total term count
    // (per channel, where importance is the magnitude itself); per-pixel K can only be worse.
    const int n = 8;
    auto t = test::lobeTransport(6, 6, n, 44);
    for (int k : {12, 30, 60}) {
        const auto perPixel = compress(*t, withTerms(k, RgbMode::PerChannel));
        const auto image =
            compress(*t, withTerms(k, RgbMode::PerChannel, TermSelection::Magnitude, TermBudget::Image));
        EXPECT_LT(frobeniusError(*t, image), frobeniusError(*t, perPixel)) << "K=" << k;
        // The same number of stored details (padding aside), in every channel.
        auto details = [&](const CompressedTransport& c, int ch) {
            size_t d = 0;
            for (uint32_t p = 0; p < t->pixelCount(); ++p) {
                const size_t l = size_t(p) * 3 + size_t(ch);
                for (uint64_t q = c.view().offsets[l]; q < c.view().offsets[l + 1]; ++q)
                    d += !haar::isScaling(c.channelTerms()[q] >> 16, n);
            }
            return d;
        };
        for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(details(image, ch), details(perPixel, ch)) << "K=" << k;
    }
}

TEST(Compress, BlackPixelsCompressToNothing) {
    InMemoryTransport t(2, 1, 4);
    t.row(1)[5] = Rgb(0.25f);
    const CompressedTransport c = compress(t, withTerms(20));
    EXPECT_EQ(c.view().offsets[1], 0u);         // pixel 0: no terms at all
    EXPECT_EQ(c.view().offsets[2], 8u);         // pixel 1: a delta has 1 + 3·log2(4) = 7 terms → 8
    EXPECT_EQ(c.decodeRow(1).size(), 6u + 6u);  // 6 scaling + the delta's 6 details
    const ImageRgb img = relight(c, CubeMap(4, Rgb(2.0f)), Kernel::Scalar);
    EXPECT_EQ(img.pixels[0], Rgb(0));
    EXPECT_NEAR(img.pixels[1].g, 0.5f, 1e-6f);
}

TEST(Compress, RejectsWhatItCannotStore) {
    InMemoryTransport odd(1, 1, 3);
    try {
        compress(odd, CompressionSettings{});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "prt: light face resolution 3 is not a power of two (Haar wavelets)");
    }
    InMemoryTransport big(1, 1, 128);
    try {
        compress(big, CompressionSettings{});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("6·N² must be at most 65536 (N ≤ 64)"), std::string::npos)
            << e.what();
    }
    InMemoryTransport ok(1, 1, 2);
    try {
        compress(ok, withTerms(5));
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(),
                     "prt: terms per pixel must be at least 6 (the face scaling coefficients), got 5");
    }
}

TEST(Compress, CancelsWhenAsked) {
    auto t = test::lobeTransport(32, 32, 4);  // 4 blocks of 256 rows
    int calls = 0;
    EXPECT_THROW(compress(*t, withTerms(20), [&](double) { return ++calls < 2; }), Cancelled);
    EXPECT_EQ(calls, 2);
}

TEST(Compress, SettingsHashAndDescription) {
    CompressionSettings a, b;
    EXPECT_EQ(a.hash(), b.hash());
    b.terms = 501;
    EXPECT_NE(a.hash(), b.hash());
    b = a;
    b.rgb = RgbMode::PerChannel;
    EXPECT_NE(a.hash(), b.hash());
    b = a;
    b.selection = TermSelection::AreaWeighted;
    EXPECT_NE(a.hash(), b.hash());
    EXPECT_EQ(a.describe(), "terms=500 selection=magnitude rgb=max-channel budget=image");
    b = a;
    b.budget = TermBudget::PerPixel;
    EXPECT_NE(a.hash(), b.hash());
    EXPECT_EQ(b.describe(), "terms=500 selection=magnitude rgb=max-channel budget=per-pixel");
}

}  // namespace
}  // namespace envy
