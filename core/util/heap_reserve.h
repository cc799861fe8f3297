#pragma once
/// \file Touched headroom at the top of the heap, so fresh results do not pay first-touch
/// page faults on the interactive path.
///
/// An interactive edit makes new result buffers (a 256² preview is 786 KB), and the evaluator's
/// memo keeps the old ones, so the heap grows with every edit until the memo's budget is full.
/// Growing means touching pages the process has never used. On the 2-core VMs we develop on
/// that costs 10–30 µs per 4 KiB page (measured; transparent huge pages do not help there):
/// 2–5 ms per preview image, 10–20 ms per blur edit, several times the computation itself
/// (docs/benchmarks.md). Memory the process already touched and freed is fast to reuse, so
/// a low-priority thread keeps a reserve of touched free memory at the heap's top, refilled
/// after each evaluation (poke()), in the idle time between a user's edits.
///
/// Only glibc's malloc is steered (configureMalloc()); elsewhere start() does nothing.
#include <cstddef>

namespace envy {

class HeapReserve {
public:
    static constexpr size_t kDefaultHeadroom = size_t(64) << 20;

    /// Steers glibc's malloc to keep what the process touched: result-sized blocks from the
    /// heap rather than mmap, and no trimming below 1 GiB of free top. start() does this too,
    /// and limits malloc to one arena, so a refill lands where every thread allocates.
    static void configureMalloc();

    /// Process-wide and idempotent: configures malloc and starts the refill thread, which
    /// tops the reserve up to \p headroomBytes at once and after every poke().
    static void start(size_t headroomBytes = kDefaultHeadroom);
    /// Stops and joins the refill thread (an unfinished top-up stops within a megabyte).
    static void stop();
    static bool running();

    /// Asks the refill thread to check the reserve; cheap, and a no-op when not running.
    static void poke();
    /// Blocks until the reserve is full again (or the thread is not running).
    static void waitIdle();

    /// Free bytes at the top of the main heap (glibc: mallinfo2().keepcost); 0 where unknown.
    static size_t topFreeBytes();
    /// Bytes the refill thread has touched since start().
    static size_t bytesTouched();
};

}  // namespace envy
