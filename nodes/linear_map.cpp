#include "nodes/linear_map.h"

#include <algorithm>
#include <string>

#include "core/util/error.h"
#include "nodes/value.h"

namespace envy::nodes {

MapBasis::MapBasis(std::shared_ptr<const CubeMap> map) : map_(std::move(map)) {
    if (!map_) throw Error("a map basis needs a map");
}

std::shared_ptr<const ImageRgb> MapBasis::findRender(uint64_t key) const {
    std::lock_guard lock(mu_);
    for (const auto& [k, render] : renders_)
        if (k == key) return render.lock();
    return nullptr;
}

void MapBasis::rememberRender(uint64_t key, const std::shared_ptr<const ImageRgb>& render) const {
    std::lock_guard lock(mu_);
    std::erase_if(renders_, [&](const auto& entry) { return entry.first == key || entry.second.expired(); });
    renders_.emplace_back(key, render);
}

bool MapBasis::seenBy(uint64_t key) const {
    std::lock_guard lock(mu_);
    if (std::find(seen_.begin(), seen_.end(), key) != seen_.end()) return true;
    seen_.push_back(key);
    return false;
}

LinearMap::LinearMap(std::vector<Term> terms, std::shared_ptr<const CubeMap> sum)
    : terms_(std::move(terms)), sum_(std::move(sum)) {
    faceRes_ = terms_.empty() ? 0 : terms_.front().basis->map().faceRes();
}

std::shared_ptr<const LinearMap> LinearMap::of(std::shared_ptr<const CubeMap> map) {
    auto basis = std::make_shared<const MapBasis>(std::move(map));
    auto sum = basis->mapPtr();
    return std::shared_ptr<const LinearMap>(new LinearMap({Term{std::move(basis), Rgb(1)}}, std::move(sum)));
}

std::shared_ptr<const LinearMap> LinearMap::of(CubeMap map) { return of(std::make_shared<const CubeMap>(std::move(map))); }

std::shared_ptr<const LinearMap> LinearMap::make(std::vector<Term> terms) {
    if (terms.size() == 1 && terms.front().weight == Rgb(1)) {
        auto sum = terms.front().basis->mapPtr();
        return std::shared_ptr<const LinearMap>(new LinearMap(std::move(terms), std::move(sum)));
    }
    auto out = std::shared_ptr<const LinearMap>(new LinearMap(std::move(terms), nullptr));
    if (out->terms_.size() > kMaxTerms) return of(out->mapPtr());
    return out;
}

std::shared_ptr<const LinearMap> LinearMap::scaled(const LinearMap& a, const Rgb& weight) {
    std::vector<Term> terms(a.terms_.begin(), a.terms_.end());
    for (Term& t : terms) t.weight *= weight;
    return make(std::move(terms));
}

std::shared_ptr<const LinearMap> LinearMap::sum(const LinearMap& a, const LinearMap& b) {
    if (a.faceRes_ != b.faceRes_)
        throw Error("cannot add maps of " + std::to_string(a.faceRes_) + "² and " + std::to_string(b.faceRes_) +
                    "² per face");
    std::vector<Term> terms(a.terms_.begin(), a.terms_.end());
    for (const Term& t : b.terms_) {
        auto same = std::find_if(terms.begin(), terms.end(), [&](const Term& u) { return u.basis == t.basis; });
        if (same != terms.end())
            same->weight += t.weight;
        else
            terms.push_back(t);
    }
    return make(std::move(terms));
}

bool LinearMap::isPlainBasis() const { return terms_.size() == 1 && terms_.front().weight == Rgb(1); }

const std::shared_ptr<const CubeMap>& LinearMap::mapPtr() const {
    std::call_once(once_, [&] {
        if (sum_) return;  // made at construction (a plain basis)
        CubeMap out = terms_.front().weight == Rgb(1) ? terms_.front().basis->map()
                                                        : terms_.front().basis->map() * terms_.front().weight;
        for (size_t i = 1; i < terms_.size(); ++i) {
            const Term& t = terms_[i];
            if (t.weight == Rgb(1))
                out += t.basis->map();
            else
                out += t.basis->map() * t.weight;
        }
        sum_ = std::make_shared<const CubeMap>(std::move(out));
    });
    return sum_;
}

size_t LinearMap::sizeBytes() const {
    size_t n = sizeof(*this);
    for (const Term& t : terms_) n += cubeMapBytes(t.basis->map());
    if (!isPlainBasis() && !terms_.empty()) n += cubeMapBytes(terms_.front().basis->map());
    return n;
}

}  // namespace envy::nodes
