#pragma once
/// \file An environment map held as a weighted sum of shared maps, Σ_i c_i·B_i.
///
/// Rendering is linear in the light (§4: B = T·L), and the edits that most often change
/// while a user drags a slider — brightness and tint (L̃f = α·Lf) and contrast (L̃f = α·Lf,
/// L̃b = β·Lb, §3.2) — only rescale a layer. Holding each layer as weights over the maps
/// that an upstream node made lets such an edit produce a new value without touching a
/// texel, and lets envy.Render re-compose renders it already made of each basis map,
/// Σ_i c_i·render(B_i), instead of multiplying the transport again. Every other consumer
/// reads map(): the sum, computed once on first use.
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <utility>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/image/image.h"

namespace envy::nodes {

/// An immutable map shared by the values built from it, with the renders made of it.
///
/// The renders are remembered weakly: the Render output that made them holds them, so
/// they live exactly as long as that output stays in the evaluator's cache and are
/// counted against its memory budget there.
class MapBasis {
public:
    explicit MapBasis(std::shared_ptr<const CubeMap> map);

    const CubeMap& map() const { return *map_; }
    const std::shared_ptr<const CubeMap>& mapPtr() const { return map_; }

    /// Thread-safe. The render made for \p key (a digest of the transport and the render
    /// settings), or null if none is held any more.
    std::shared_ptr<const ImageRgb> findRender(uint64_t key) const;
    /// Thread-safe. Remembers \p render for \p key (weakly; dead entries are dropped).
    void rememberRender(uint64_t key, const std::shared_ptr<const ImageRgb>& render) const;
    /// Thread-safe. Whether a render for \p key has met this basis before (marking it so).
    bool seenBy(uint64_t key) const;

private:
    std::shared_ptr<const CubeMap> map_;
    mutable std::mutex mu_;
    mutable std::vector<std::pair<uint64_t, std::weak_ptr<const ImageRgb>>> renders_;
    mutable std::vector<uint64_t> seen_;
};

/// Σ_i c_i·B_i with RGB weights c_i over shared basis maps of one face resolution.
class LinearMap {
public:
    struct Term {
        std::shared_ptr<const MapBasis> basis;
        Rgb weight;
    };
    /// More terms than this are summed into one new basis: a render then costs one
    /// transport pass per basis that has none yet, and long chains of merges would
    /// otherwise keep every intermediate map alive.
    static constexpr size_t kMaxTerms = 8;

    /// The map itself: one term of weight 1, sharing \p map (no copy).
    static std::shared_ptr<const LinearMap> of(std::shared_ptr<const CubeMap> map);
    static std::shared_ptr<const LinearMap> of(CubeMap map);
    /// \p weight · \p a, sharing a's bases.
    static std::shared_ptr<const LinearMap> scaled(const LinearMap& a, const Rgb& weight);
    /// a + b; terms on the same basis combine. Throws envy::Error if the face resolutions differ.
    static std::shared_ptr<const LinearMap> sum(const LinearMap& a, const LinearMap& b);

    std::span<const Term> terms() const { return terms_; }
    int faceRes() const { return faceRes_; }
    /// Thread-safe. Σ_i c_i·B_i, computed on first use and kept; the basis itself (no copy)
    /// for one term of weight 1. The sum runs in term order, so fg·α + bg is the same
    /// float arithmetic as multiplying and adding the maps directly.
    const std::shared_ptr<const CubeMap>& mapPtr() const;
    const CubeMap& map() const { return *mapPtr(); }
    /// Bytes of the bases plus the sum (counted whether made yet or not: an upper bound).
    size_t sizeBytes() const;

private:
    LinearMap(std::vector<Term> terms, std::shared_ptr<const CubeMap> sum);
    static std::shared_ptr<const LinearMap> make(std::vector<Term> terms);
    bool isPlainBasis() const;

    std::vector<Term> terms_;
    int faceRes_ = 0;
    mutable std::once_flag once_;
    mutable std::shared_ptr<const CubeMap> sum_;
};

}  // namespace envy::nodes
