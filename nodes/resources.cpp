#include "nodes/resources.h"

#include "core/util/error.h"

namespace envy::nodes {

std::shared_ptr<const void> SharedResources::findErased(uint64_t key, std::type_index type) const {
    std::lock_guard lock(mu_);
    const auto it = slots_.find(std::make_pair(key, type));
    return it == slots_.end() ? nullptr : it->second.value.lock();
}

std::shared_ptr<const void> SharedResources::acquireErased(uint64_t key, std::type_index type,
                                                           const std::function<std::shared_ptr<const void>()>& make) const {
    const auto k = std::make_pair(key, type);
    std::promise<std::shared_ptr<const void>> promise;
    for (;;) {
        std::unique_lock lock(mu_);
        Slot& slot = slots_[k];
        if (auto live = slot.value.lock()) return live;
        if (slot.pending.valid()) {
            auto pending = slot.pending;
            lock.unlock();
            try {
                return pending.get();  // rethrows the maker's exception
            } catch (const Cancelled&) {
                // The maker's evaluation was cancelled, not necessarily this one (a preview
                // and a background render share the scene's transport): make it here; \p make
                // reports to this caller's progress, which throws if it is cancelled too.
                continue;
            }
        }
        slot.pending = promise.get_future().share();
        ++makes_;
        break;
    }
    std::shared_ptr<const void> made;
    try {
        made = make();
    } catch (...) {
        {
            std::lock_guard lock(mu_);
            slots_.erase(k);
        }
        promise.set_exception(std::current_exception());
        throw;
    }
    {
        std::lock_guard lock(mu_);
        Slot& slot = slots_[k];
        slot.value = made;
        if (holding_ == Holding::Strong) slot.strong = made;
        slot.pending = {};
        // Drop slots whose resources died, so the table does not grow without bound.
        for (auto it = slots_.begin(); it != slots_.end();) {
            if (!it->second.pending.valid() && it->second.value.expired()) it = slots_.erase(it);
            else ++it;
        }
    }
    promise.set_value(made);
    return made;
}

size_t SharedResources::liveCount() const {
    std::lock_guard lock(mu_);
    size_t n = 0;
    for (const auto& [k, slot] : slots_)
        if (!slot.value.expired()) ++n;
    return n;
}

size_t SharedResources::makeCount() const {
    std::lock_guard lock(mu_);
    return makes_;
}

}  // namespace envy::nodes
