#include "core/util/heap_reserve.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#define ENVY_HEAP_RESERVE 1
#endif

namespace envy {
namespace {

struct ReserveState {
    std::mutex mutex;
    std::condition_variable wake;  // poke() and stop() → the refill thread
    std::condition_variable idle;  // the refill thread → waitIdle()
    std::thread thread;
    size_t headroom = 0;
    bool running = false;
    bool poked = false;
    bool busy = false;
    std::atomic<bool> stopping{false};
    std::atomic<size_t> touched{0};
};

ReserveState& state() {
    static ReserveState s;
    return s;
}

#ifdef ENVY_HEAP_RESERVE
/// Takes \p bytes from the heap, writes every page (the write, not a read or MADV_POPULATE,
/// is what makes the VM back the page), and gives it back: it rejoins the top chunk, which
/// M_TRIM_THRESHOLD keeps from being returned to the kernel.
void touchAndRelease(ReserveState& s, size_t bytes) {
    auto* p = static_cast<unsigned char*>(std::malloc(bytes));
    if (!p) return;
    constexpr size_t kStep = size_t(1) << 20;
    for (size_t at = 0; at < bytes && !s.stopping.load(std::memory_order_relaxed); at += kStep) {
        const size_t n = std::min(kStep, bytes - at);
        std::memset(p + at, 0, n);
        s.touched.fetch_add(n, std::memory_order_relaxed);
    }
    // The compiler may drop a malloc/memset/free whose memory is never read; this says it is.
    __asm__ volatile("" : : "r"(p) : "memory");
    std::free(p);
}

void refillLoop(ReserveState& s) {
    // Below the interactive threads: a refill only uses what the edits leave idle.
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
    std::unique_lock lock(s.mutex);
    for (;;) {
        s.wake.wait(lock, [&] { return s.poked || s.stopping.load(); });
        if (s.stopping.load()) break;
        s.poked = false;
        s.busy = true;
        const size_t headroom = s.headroom;
        lock.unlock();
        // Twice at most: another thread may take the top while we hold it, leaving our freed
        // block as a (still touched, still usable) hole below; we do not chase it further.
        for (int round = 0; round < 2 && !s.stopping.load(); ++round) {
            const size_t top = HeapReserve::topFreeBytes();
            if (top >= headroom) break;
            touchAndRelease(s, headroom);
        }
        lock.lock();
        s.busy = false;
        s.idle.notify_all();
    }
    s.busy = false;
    s.idle.notify_all();
}
#endif

}  // namespace

void HeapReserve::configureMalloc() {
#ifdef ENVY_HEAP_RESERVE
    // Results (up to hundreds of MB) come from the heap, not from mmap, and freed memory is
    // kept rather than returned: either would make the next result touch fresh pages again.
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

void HeapReserve::start(size_t headroomBytes) {
#ifdef ENVY_HEAP_RESERVE
    ReserveState& s = state();
    std::lock_guard lock(s.mutex);
    s.headroom = headroomBytes;
    if (s.running) {
        s.poked = true;
        s.wake.notify_one();
        return;
    }
    configureMalloc();
    // One arena: a refill from the reserve's thread must land where the evaluating threads
    // allocate (threads that already have an arena of their own keep it).
    mallopt(M_ARENA_MAX, 1);
    static const bool stopsAtExit = (std::atexit([] { HeapReserve::stop(); }), true);
    (void)stopsAtExit;
    s.stopping = false;
    s.running = true;
    s.poked = true;
    s.thread = std::thread([&s] { refillLoop(s); });
#else
    (void)headroomBytes;
#endif
}

void HeapReserve::stop() {
    ReserveState& s = state();
    std::thread t;
    {
        std::lock_guard lock(s.mutex);
        if (!s.running) return;
        s.stopping = true;
        s.running = false;
        s.wake.notify_one();
        t = std::move(s.thread);
    }
    t.join();
}

bool HeapReserve::running() {
    ReserveState& s = state();
    std::lock_guard lock(s.mutex);
    return s.running;
}

void HeapReserve::poke() {
    ReserveState& s = state();
    std::lock_guard lock(s.mutex);
    if (!s.running) return;
    s.poked = true;
    s.wake.notify_one();
}

void HeapReserve::waitIdle() {
    ReserveState& s = state();
    std::unique_lock lock(s.mutex);
    s.idle.wait(lock, [&] { return !s.running || (!s.poked && !s.busy); });
}

size_t HeapReserve::topFreeBytes() {
#ifdef ENVY_HEAP_RESERVE
    return mallinfo2().keepcost;
#else
    return 0;
#endif
}

size_t HeapReserve::bytesTouched() { return state().touched.load(); }

}  // namespace envy
