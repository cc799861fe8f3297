#pragma once
/// \file The evaluator's memo: node results by cache key, under a byte budget.
///
/// Keys are hashes of node type, parameters at the frame and upstream keys (evaluator.h), so
/// an entry stays valid however the graph changes: changing a value and changing it back
/// finds the old result. When the bytes held exceed the budget, the least recently used
/// entries go first.
#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "nodes/value.h"

namespace envy::nodes {

/// All outputs of one node evaluation, in declaration order.
using NodeOutputs = std::vector<ValuePtr>;

/// Thread-safe LRU cache of node outputs.
class ValueCache {
public:
    explicit ValueCache(size_t budgetBytes) : budget_(budgetBytes) {}

    /// The entry for \p key (now the most recently used), or null.
    std::shared_ptr<const NodeOutputs> find(uint64_t key);
    /// Whether \p key is held (does not count as a use).
    bool contains(uint64_t key) const;
    /// Stores \p outputs of \p bytes under \p key and evicts the least recently used entries
    /// until the budget holds again. A result larger than the whole budget is not kept.
    void insert(uint64_t key, std::shared_ptr<const NodeOutputs> outputs, size_t bytes);

    void setBudget(size_t bytes);
    size_t budget() const;
    size_t bytes() const;
    size_t size() const;
    /// Entries evicted so far.
    size_t evictions() const;
    void clear();

private:
    void evictLocked();
    struct Entry {
        std::shared_ptr<const NodeOutputs> outputs;
        size_t bytes;
        std::list<uint64_t>::iterator lru;
    };
    mutable std::mutex mu_;
    size_t budget_;
    size_t bytes_ = 0;
    size_t evictions_ = 0;
    std::list<uint64_t> lru_;  ///< front = most recent
    std::unordered_map<uint64_t, Entry> map_;
};

}  // namespace envy::nodes
