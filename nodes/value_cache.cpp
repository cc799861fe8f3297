#include "nodes/value_cache.h"

namespace envy::nodes {

std::shared_ptr<const NodeOutputs> ValueCache::find(uint64_t key) {
    std::lock_guard lock(mu_);
    auto it = map_.find(key);
    if (it == map_.end()) return nullptr;
    lru_.splice(lru_.begin(), lru_, it->second.lru);
    return it->second.outputs;
}

bool ValueCache::contains(uint64_t key) const {
    std::lock_guard lock(mu_);
    return map_.count(key) != 0;
}

void ValueCache::insert(uint64_t key, std::shared_ptr<const NodeOutputs> outputs, size_t bytes) {
    std::lock_guard lock(mu_);
    if (auto it = map_.find(key); it != map_.end()) {
        bytes_ -= it->second.bytes;
        lru_.erase(it->second.lru);
        map_.erase(it);
    }
    if (bytes > budget_) return;
    lru_.push_front(key);
    map_.emplace(key, Entry{std::move(outputs), bytes, lru_.begin()});
    bytes_ += bytes;
    evictLocked();
}

void ValueCache::evictLocked() {
    while (bytes_ > budget_ && !lru_.empty()) {
        const uint64_t victim = lru_.back();
        auto it = map_.find(victim);
        bytes_ -= it->second.bytes;
        map_.erase(it);
        lru_.pop_back();
        ++evictions_;
    }
}

void ValueCache::setBudget(size_t b) {
    std::lock_guard lock(mu_);
    budget_ = b;
    evictLocked();
}

size_t ValueCache::budget() const {
    std::lock_guard lock(mu_);
    return budget_;
}
size_t ValueCache::bytes() const {
    std::lock_guard lock(mu_);
    return bytes_;
}
size_t ValueCache::size() const {
    std::lock_guard lock(mu_);
    return map_.size();
}
size_t ValueCache::evictions() const {
    std::lock_guard lock(mu_);
    return evictions_;
}

void ValueCache::clear() {
    std::lock_guard lock(mu_);
    map_.clear();
    lru_.clear();
    bytes_ = 0;
}

}  // namespace envy::nodes
