#include "core/util/heap_reserve.h"

#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cstring>
#include <memory>

namespace envy {
namespace {

long minorFaults() {
    rusage r{};
    getrusage(RUSAGE_SELF, &r);
    return r.ru_minflt;
}

/// Writes every page of \p n bytes at \p p and returns the minor faults that took.
long faultsToWrite(unsigned char* p, size_t n) {
    const long before = minorFaults();
    for (size_t i = 0; i < n; i += 4096) p[i] = static_cast<unsigned char>(i);
    __asm__ volatile("" : : "r"(p) : "memory");
    return minorFaults() - before;
}

constexpr size_t kHeadroom = size_t(24) << 20;
constexpr size_t kBlock = size_t(8) << 20;
constexpr long kPages = long(kBlock / 4096);

TEST(HeapReserve, ResultsComeFromTouchedMemoryAndTheReserveRefills) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer replaces glibc's malloc, whose top-of-heap reserve this measures";
#endif
#ifndef __GLIBC__
    GTEST_SKIP() << "the reserve steers glibc's malloc only";
#endif
    HeapReserve::start(kHeadroom);
    ASSERT_TRUE(HeapReserve::running());
    HeapReserve::waitIdle();
    EXPECT_GE(HeapReserve::topFreeBytes(), kHeadroom);
    EXPECT_GT(HeapReserve::bytesTouched(), 0u);

    // The control: fresh pages from the kernel fault once each, so the counter can see them.
    auto* fresh = static_cast<unsigned char*>(
        mmap(nullptr, kBlock, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
    ASSERT_NE(fresh, MAP_FAILED);
    EXPECT_GE(faultsToWrite(fresh, kBlock), kPages * 9 / 10);
    munmap(fresh, kBlock);

    // A result-sized block from malloc lands in the touched reserve: almost no faults.
    std::unique_ptr<unsigned char[]> a(new unsigned char[kBlock]);
    EXPECT_LE(faultsToWrite(a.get(), kBlock), kPages / 20);
    // Taking a second and third block leaves the top short; a poke tops it up again.
    std::unique_ptr<unsigned char[]> b(new unsigned char[kBlock]);
    std::unique_ptr<unsigned char[]> c(new unsigned char[kBlock]);
    faultsToWrite(b.get(), kBlock);
    faultsToWrite(c.get(), kBlock);
    const size_t touchedBefore = HeapReserve::bytesTouched();
    HeapReserve::poke();
    HeapReserve::waitIdle();
    EXPECT_GT(HeapReserve::bytesTouched(), touchedBefore);
    EXPECT_GE(HeapReserve::topFreeBytes(), kHeadroom);
    std::unique_ptr<unsigned char[]> d(new unsigned char[kBlock]);
    EXPECT_LE(faultsToWrite(d.get(), kBlock), kPages / 20);

    HeapReserve::stop();
    EXPECT_FALSE(HeapReserve::running());
    HeapReserve::poke();      // a no-op when stopped
    HeapReserve::waitIdle();  // returns at once when stopped
}

}  // namespace
}  // namespace envy
