#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include "core/util/error.h"
#include "core/util/hash.h"
#include "core/util/math.h"
#include "core/util/progress.h"

namespace envy {
namespace {

TEST(Hash, StableDistinctAndSeeded) {
    const char* s = "envyLight";
    EXPECT_EQ(hashBytes(s, 9), hashBytes(s, 9));
    EXPECT_NE(hashBytes(s, 9), hashBytes(s, 8));
    EXPECT_NE(hashBytes(s, 9, 1), hashBytes(s, 9, 2));
    // Every length from 0 to 100 and a one-bit flip anywhere give distinct digests.
    std::vector<unsigned char> buf(100);
    for (size_t i = 0; i < buf.size(); ++i) buf[i] = (unsigned char)(i * 37);
    std::set<uint64_t> seen;
    for (size_t n = 0; n <= buf.size(); ++n) seen.insert(hashBytes(buf.data(), n));
    for (size_t i = 0; i < buf.size(); ++i) {
        buf[i] ^= 1;
        seen.insert(hashBytes(buf.data(), buf.size()));
        buf[i] ^= 1;
    }
    EXPECT_EQ(seen.size(), 201u);
    EXPECT_EQ(hex64(0x0123456789abcdefull), "0123456789abcdef");
    EXPECT_NE(Hasher().str("ab").str("c").digest(), Hasher().str("a").str("bc").digest());
}

TEST(Math, EulerAnglesApplyXThenYThenZ) {
    const Mat3 r = eulerXyzDegrees(Vec3(90, 0, 0));
    EXPECT_NEAR(glm::distance(r * Vec3(0, 1, 0), Vec3(0, 0, 1)), 0, 1e-6);
    const Mat3 rz = eulerXyzDegrees(Vec3(0, 0, 90));
    EXPECT_NEAR(glm::distance(rz * Vec3(1, 0, 0), Vec3(0, 1, 0)), 0, 1e-6);
    // X first, then Z: +Y → +Z (X) → stays +Z (Z about z).
    const Mat3 rxz = eulerXyzDegrees(Vec3(90, 0, 90));
    EXPECT_NEAR(glm::distance(rxz * Vec3(0, 1, 0), Vec3(0, 0, 1)), 0, 1e-6);
    EXPECT_NEAR(glm::distance(rxz * Vec3(1, 0, 0), Vec3(0, 1, 0)), 0, 1e-6);
}

TEST(Math, EulerAnglesOfARotationGiveItBack) {
    // Random angles within the canonical ranges come back as they were; any angles give a
    // matrix-identical rotation, also at gimbal lock.
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 200; ++i) {
        const Vec3 a(179 * u(rng), 89 * u(rng), 179 * u(rng));
        const Vec3 back = eulerXyzDegreesOf(eulerXyzDegrees(a));
        EXPECT_NEAR(glm::distance(back, a), 0, 2e-3) << a.x << " " << a.y << " " << a.z;
    }
    for (const Vec3& a : {Vec3(30, 90, 40), Vec3(-20, -90, 10), Vec3(200, 120, -300), Vec3(0, 0, 180)}) {
        const Mat3 r = eulerXyzDegrees(a), back = eulerXyzDegrees(eulerXyzDegreesOf(r));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(glm::distance(back[c], r[c]), 0, 1e-4) << a.x << " " << a.y << " " << a.z;
    }
}

TEST(Math, MinimalRotationAlignsAndIsMinimal) {
    std::mt19937 rng(7);
    std::normal_distribution<float> g;
    for (int t = 0; t < 200; ++t) {
        const Vec3 a = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
        const Vec3 b = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
        const Quat q = minimalRotation(a, b);
        EXPECT_NEAR(glm::distance(q * a, b), 0, 1e-5);
        // Minimal: the rotation angle is the angle between a and b; the axis ⟂ both.
        EXPECT_NEAR(glm::angle(q), std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f)), 2e-3);
    }
    const Quat flip = minimalRotation(Vec3(0, 1, 0), Vec3(0, -1, 0));
    EXPECT_NEAR(glm::distance(flip * Vec3(0, 1, 0), Vec3(0, -1, 0)), 0, 1e-5);
}

TEST(Progress, ReportsMonotonicallyAndCancels) {
    std::vector<double> seen;
    ProgressTracker t([&](double f) { seen.push_back(f); return f < 0.5; }, 1000);
    bool keepGoing = true;
    for (int i = 0; i < 1000 && keepGoing; ++i) keepGoing = t.advance();
    EXPECT_FALSE(keepGoing);
    EXPECT_TRUE(t.cancelled());
    EXPECT_THROW(t.throwIfCancelled(), Cancelled);
    ASSERT_FALSE(seen.empty());
    for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
    EXPECT_GE(seen.back(), 0.5);
    EXPECT_LT(seen.size(), 60u);  // throttled to ~1% steps
}

TEST(Progress, SafeFromManyThreads) {
    std::atomic<int> calls{0};
    ProgressTracker t([&](double) { ++calls; return true; }, 40000);
    std::vector<std::thread> threads;
    for (int k = 0; k < 4; ++k) threads.emplace_back([&] { for (int i = 0; i < 10000; ++i) t.advance(); });
    for (auto& th : threads) th.join();
    EXPECT_FALSE(t.cancelled());
    EXPECT_GT(calls.load(), 0);
    EXPECT_LE(calls.load(), 110);
}

TEST(Error, ComposesWhereAndWhat) {
    const Error e("scene.json:3:7", "unexpected '}'");
    EXPECT_STREQ(e.what(), "scene.json:3:7: unexpected '}'");
    EXPECT_EQ(e.where(), "scene.json:3:7");
    EXPECT_STREQ(Error("plain").what(), "plain");
}

}  // namespace
}  // namespace envy
