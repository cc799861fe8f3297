#pragma once
/// \file 64-bit content hashing, for cache keys and file checksums.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace envy {

/// Fast non-cryptographic 64-bit hash of a byte range (xxHash64-style mixing, own
/// implementation); stable across runs and machines of the same endianness.
uint64_t hashBytes(const void* data, size_t size, uint64_t seed = 0);

/// Incremental hasher: feed values, read a digest. Order matters.
class Hasher {
public:
    explicit Hasher(uint64_t seed = 0x9E3779B97F4A7C15ull) : state_(seed) {}
    Hasher& bytes(const void* data, size_t size) {
        state_ = hashBytes(data, size, state_);
        return *this;
    }
    Hasher& str(std::string_view s) {
        uint64_t n = s.size();
        bytes(&n, sizeof n);
        return bytes(s.data(), s.size());
    }
    template <class T>
    Hasher& pod(const T& v) {
        return bytes(&v, sizeof v);
    }
    uint64_t digest() const { return state_; }

private:
    uint64_t state_;
};

/// Lower-case 16-digit hex of a 64-bit value.
std::string hex64(uint64_t v);

}  // namespace envy
