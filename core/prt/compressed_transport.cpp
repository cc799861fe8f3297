#include "core/prt/compressed_transport.h"

#include <map>

#include "core/prt/haar.h"
#include "core/prt/half.h"
#include "core/util/error.h"
#include "core/util/hash.h"

namespace envy {

void CompressionSettings::validate() const {
    if (terms < 6)
        throw Error("prt", "terms per pixel must be at least 6 (the face scaling coefficients), got " +
                               std::to_string(terms));
}

uint64_t CompressionSettings::hash() const {
    return Hasher()
        .str("envy.prt.compression.v2")
        .pod(terms)
        .pod(uint8_t(selection))
        .pod(uint8_t(rgb))
        .pod(uint8_t(budget))
        .digest();
}

const char* toString(RgbMode m) {
    switch (m) {
        case RgbMode::Luminance:
            return "luminance";
        case RgbMode::MaxChannel:
            return "max-channel";
        case RgbMode::PerChannel:
            return "per-channel";
    }
    return "?";
}

const char* toString(TermSelection s) {
    return s == TermSelection::AreaWeighted ? "area-weighted" : "magnitude";
}

const char* toString(TermBudget b) { return b == TermBudget::Image ? "image" : "per-pixel"; }

std::string CompressionSettings::describe() const {
    return "terms=" + std::to_string(terms) + " selection=" + toString(selection) + " rgb=" + toString(rgb) +
           " budget=" + toString(budget);
}

CompressedTransport::CompressedTransport(const View& view, std::shared_ptr<const void> keepAlive)
    : v_(view), keep_(std::move(keepAlive)) {}

size_t CompressedTransport::bytesPerRelight() const {
    return size_t(termCount()) * termBytes() + v_.offsets.size_bytes() + v_.scales.size_bytes() +
           v_.scaling.size_bytes();
}

std::vector<SparseTerm> CompressedTransport::decodeRow(uint32_t p) const {
    const uint32_t n = uint32_t(v_.lightFaceRes);
    const uint32_t face = n * n;
    std::map<uint32_t, Rgb> details;
    if (!perChannel()) {
        const float s = v_.scales[p];
        for (uint64_t t = v_.offsets[p]; t < v_.offsets[p + 1]; ++t) {
            const uint64_t w = sharedTerms()[t];
            const uint32_t idx = uint32_t(w >> 48);
            if (haar::isScaling(idx, int(n))) continue;  // padding (index 0, value 0)
            details[idx] = Rgb(halfToFloat(uint16_t(w)), halfToFloat(uint16_t(w >> 16)),
                               halfToFloat(uint16_t(w >> 32))) *
                           s;
        }
    } else {
        for (int c = 0; c < 3; ++c) {
            const size_t l = size_t(p) * 3 + size_t(c);
            for (uint64_t t = v_.offsets[l]; t < v_.offsets[l + 1]; ++t) {
                const uint32_t w = channelTerms()[t];
                const uint32_t idx = w >> 16;
                if (haar::isScaling(idx, int(n))) continue;
                details.try_emplace(idx, Rgb(0)).first->second[c] = halfToFloat(uint16_t(w)) * v_.scales[l];
            }
        }
    }
    std::vector<SparseTerm> row;
    row.reserve(6 + details.size());
    for (uint32_t f = 0; f < 6; ++f) {
        const float* s = &v_.scaling[(size_t(p) * 6 + f) * 3];
        row.push_back({f * face, Rgb(s[0], s[1], s[2])});
    }
    for (const auto& [idx, v] : details) row.push_back({idx, v});
    return row;
}

}  // namespace envy
