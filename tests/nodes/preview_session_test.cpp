// The preview session: the newest request wins, stale work is cancelled, work still wanted
// is not, failures come back as results, and nothing blocks the requesting thread.
#include "nodes/preview_session.h"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <vector>

#include "nodes/graph.h"
#include "test_types.h"

namespace envy::nodes {
namespace {

using testing::runs;
using testing::testRegistry;

/// src → slow → gain, and an unrelated src2 → other branch.
class PreviewSessionTest : public ::testing::Test {
protected:
    PreviewSessionTest() : g(testRegistry()) {
        runs().reset();
        g.addNode("test.Const", "src");
        g.addNode("test.Slow", "slow");
        g.addNode("test.Add", "gain");
        g.connect({"src", "envmap"}, {"slow", "envmap"});
        g.connect({"slow", "envmap"}, {"gain", "a"});
        g.addNode("test.Const", "src2");
        g.addNode("test.Add", "other");
        g.connect({"src2", "envmap"}, {"other", "a"});
    }

    PreviewRequest req(const std::string& node, int frame = 1) const {
        return {g.snapshot(), g.revision(), node, "envmap", frame};
    }

    std::vector<PreviewResult> results() {
        std::lock_guard lock(mu);
        return got;
    }

    static float red(const PreviewResult& r) {
        return testing::texel0(r.value).x;
    }

    Graph g;
    Evaluator ev;
    std::mutex mu;
    std::vector<PreviewResult> got;
    PreviewSession::Callback collect = [this](const PreviewResult& r) {
        std::lock_guard lock(mu);
        got.push_back(r);
    };
};

TEST_F(PreviewSessionTest, DeliversTheValueTaggedWithItsRequest) {
    PreviewSession s(ev, collect);
    g.setParam("gain", "gain", ParamValue(3.0));
    g.setParam("slow", "ms", ParamValue(0));
    s.request(req("gain"));
    s.waitIdle();
    const auto r = results();
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].revision, g.revision());
    EXPECT_EQ(r[0].node, "gain");
    EXPECT_EQ(r[0].error, "");
    ASSERT_TRUE(r[0].value);
    EXPECT_FLOAT_EQ(red(r[0]), 3.0f);  // Const's 1 × gain 3, computed by the graph
}

TEST_F(PreviewSessionTest, ANewerValueCancelsTheStaleEvaluationAndTheNewestIsShownLast) {
    PreviewSession s(ev, collect);
    g.setParam("slow", "ms", ParamValue(20000));  // would take 20 s unless cancelled
    s.request(req("gain"));
    while (runs()["slow"] == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    // The user drags a slider upstream: three values while the first still runs. The
    // snapshots are taken first so that the requests come within microseconds, while the
    // slow node notices a cancellation only each millisecond.
    std::vector<PreviewRequest> drag;
    for (double v : {2.0, 3.0, 4.0}) {
        g.setParam("src", "value", ParamValue(v));
        g.setParam("slow", "ms", ParamValue(1));
        drag.push_back(req("gain"));
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (const PreviewRequest& r : drag) s.request(r);
    s.waitIdle();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));  // not 20 s
    const auto r = results();
    ASSERT_FALSE(r.empty());
    EXPECT_EQ(r.back().revision, g.revision());
    EXPECT_FLOAT_EQ(red(r.back()), 4.0f);
    EXPECT_GE(s.evaluationsCancelled(), 1u);  // the 20 s one
    // Nothing is delivered twice or for a cancelled evaluation; normally the middle two
    // values are replaced before they start (2 started, 1 cancelled, 1 shown).
    EXPECT_EQ(s.evaluationsStarted(), r.size() + s.evaluationsCancelled());
    EXPECT_LE(s.evaluationsStarted(), 4u);
}

TEST_F(PreviewSessionTest, AnEditThatDoesNotChangeTheResultDoesNotInterruptIt) {
    PreviewSession s(ev, collect);
    g.setParam("slow", "ms", ParamValue(150));
    s.request(req("gain"));
    while (runs()["slow"] == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    g.setParam("other", "gain", ParamValue(5.0));  // another branch: same key for "gain"
    s.request(req("gain"));
    s.waitIdle();
    EXPECT_EQ(s.evaluationsCancelled(), 0u);
    EXPECT_EQ(runs()["slow"], 1);  // the second request was a cache hit
    const auto r = results();
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[1].revision, g.revision());
    EXPECT_EQ(r[0].value, r[1].value);
}

TEST_F(PreviewSessionTest, AFailingNodeComesBackAsAnErrorAndTheSessionGoesOn) {
    PreviewSession s(ev, collect);
    g.addNode("test.Fail", "bad");
    g.setParam("bad", "message", ParamValue(std::string("no light here")));
    g.connect({"src", "envmap"}, {"bad", "envmap"});
    s.request(req("bad"));
    s.waitIdle();
    g.setParam("slow", "ms", ParamValue(0));
    s.request(req("gain"));
    s.request(req("nosuchnode"));
    s.waitIdle();
    const auto r = results();
    ASSERT_GE(r.size(), 2u);
    EXPECT_EQ(r[0].errorNode, "bad");
    EXPECT_NE(r[0].error.find("no light here"), std::string::npos) << r[0].error;
    EXPECT_FALSE(r[0].value);
    // "gain" was replaced by the unknown node before it ran, or ran first; either way the
    // last result is the unknown node's error, and it names it.
    EXPECT_NE(r.back().error.find("nosuchnode"), std::string::npos) << r.back().error;
}

TEST_F(PreviewSessionTest, CancelDropsThePendingRequestAndTheDestructorStopsTheRunningOne) {
    const auto t0 = std::chrono::steady_clock::now();
    {
        PreviewSession s(ev, collect);
        g.setParam("slow", "ms", ParamValue(20000));
        s.request(req("gain"));
        while (runs()["slow"] == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        s.cancel();
        s.waitIdle();
        EXPECT_FALSE(s.busy());
        EXPECT_EQ(s.evaluationsCancelled(), 1u);
        s.request(req("gain"));  // runs again; the destructor must stop it
    }
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
    EXPECT_TRUE(results().empty());
}

}  // namespace
}  // namespace envy::nodes

namespace envy::nodes {
namespace {

TEST_F(PreviewSessionTest, ProgressNamesNodeStepAndRequestAndWarningsComeOnceEach) {
    // slow (40 ms, reporting) under a warning node read twice (a diamond): the reports carry
    // the request's revision and the step; the warning is listed once, and again when the
    // result is a cache hit.
    g.setParam("slow", "ms", 40);
    g.addNode("test.Warn", "warn");
    g.connect({"slow", "envmap"}, {"warn", "envmap"});
    g.disconnect({"gain", "a"});
    g.connect({"warn", "envmap"}, {"gain", "a"});
    g.connect({"warn", "envmap"}, {"gain", "b"});
    std::mutex pm;
    std::vector<std::pair<uint64_t, ProgressReport>> reports;
    PreviewSession s(ev, collect, [&](uint64_t revision, const ProgressReport& r) {
        std::lock_guard lock(pm);
        reports.emplace_back(revision, r);
    });
    s.request(req("gain"));
    s.waitIdle();
    s.request(req("gain"));  // cached now
    s.waitIdle();
    const auto all = results();
    ASSERT_EQ(all.size(), 2u);
    for (const PreviewResult& r : all) {
        ASSERT_TRUE(r.error.empty()) << r.error;
        EXPECT_EQ(r.warnings, (std::vector<std::pair<std::string, std::string>>{{"warn", "careful"}}));
    }
    std::lock_guard lock(pm);
    ASSERT_FALSE(reports.empty());
    for (const auto& [revision, r] : reports) {
        EXPECT_EQ(revision, g.revision());
        EXPECT_EQ(r.node, "slow");
        EXPECT_EQ(r.step, "slow work");
    }
    EXPECT_DOUBLE_EQ(reports.back().second.fraction, 1.0);
}

}  // namespace
}  // namespace envy::nodes
