#pragma once
/// \file Heavy resources shared by every node that needs them, computed once.
///
/// A scene's transport at one frame costs seconds to precompute and hundreds of megabytes to
/// hold, and several nodes (Select, Contrast, Render, …) read it. SharedResources hands all of
/// them the same object: the first request for a key computes it, concurrent requests for the
/// same key wait for that one computation, and later requests get the same object for as long
/// as some value still holds it.
///
/// Two holdings: the evaluator's store is weak (a resource lives while a value in the cache
/// refers to it — eviction there frees it), a scene's own store (SceneValue::resources()) is
/// strong (what was made for the scene lives as long as the Scene value).
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <typeindex>
#include <unordered_map>

namespace envy::nodes {

class SharedResources {
public:
    enum class Holding { Weak, Strong };
    explicit SharedResources(Holding holding = Holding::Weak) : holding_(holding) {}

    /// Thread-safe (the store is logically const: it only memoizes).
    /// The resource of type T for \p key, made by \p make if no live one exists. If \p make
    /// throws, every waiter gets the exception and the next request tries again — except
    /// envy::Cancelled: the maker's caller was cancelled, the waiters were not, so one of
    /// them makes it instead.
    template <class T>
    std::shared_ptr<const T> acquire(uint64_t key, const std::function<std::shared_ptr<const T>()>& make) const {
        std::shared_ptr<const void> p = acquireErased(key, std::type_index(typeid(T)), [&]() -> std::shared_ptr<const void> { return make(); });
        return std::static_pointer_cast<const T>(p);
    }

    /// Thread-safe. The live resource of type T for \p key, or null if none is made (also
    /// while one is being made: this never waits and never makes).
    template <class T>
    std::shared_ptr<const T> find(uint64_t key) const {
        return std::static_pointer_cast<const T>(findErased(key, std::type_index(typeid(T))));
    }

    /// Live (still referenced) resources.
    size_t liveCount() const;
    /// How many times a resource was made (for tests and statistics).
    size_t makeCount() const;

private:
    std::shared_ptr<const void> findErased(uint64_t key, std::type_index type) const;
    std::shared_ptr<const void> acquireErased(uint64_t key, std::type_index type,
                                              const std::function<std::shared_ptr<const void>()>& make) const;
    struct Slot {
        std::weak_ptr<const void> value;
        std::shared_ptr<const void> strong;  ///< Holding::Strong only
        std::shared_future<std::shared_ptr<const void>> pending;  ///< valid while being made
    };
    struct KeyHash {
        size_t operator()(const std::pair<uint64_t, std::type_index>& k) const {
            return size_t(k.first) ^ (k.second.hash_code() * 0x9E3779B97F4A7C15ull);
        }
    };
    Holding holding_;
    mutable std::mutex mu_;
    mutable std::unordered_map<std::pair<uint64_t, std::type_index>, Slot, KeyHash> slots_;
    mutable size_t makes_ = 0;
};

}  // namespace envy::nodes
