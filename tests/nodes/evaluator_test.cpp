// The lazy evaluator: exactly-downstream recomputation, cache keys, failures, budget,
// threads and cancellation, on tiny maps through instrumented test node types.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include <chrono>

#include <barrier>
#include <thread>
#include <vector>

#include "nodes/evaluator.h"
#include "test_types.h"

namespace envy::nodes {
namespace {

using testing::runs;
using testing::testRegistry;
using testing::texel0;

class EvaluatorTest : public ::testing::Test {
protected:
    void SetUp() override { runs().reset(); }
    Graph g{testRegistry()};
    Evaluator ev;
};

// c1 → a1 → a2 and c2 → a3: two independent chains.
void buildChains(Graph& g) {
    g.addNode("test.Const", "c1");
    g.addNode("test.Add", "a1");
    g.addNode("test.Add", "a2");
    g.addNode("test.Const", "c2");
    g.addNode("test.Add", "a3");
    g.setParam("c2", "value", 5.0);
    g.connect({"c1", "envmap"}, {"a1", "a"});
    g.connect({"a1", "envmap"}, {"a2", "a"});
    g.connect({"c2", "envmap"}, {"a3", "a"});
}

TEST_F(EvaluatorTest, TimingReportsEachNodeThatRanWithItsOwnTime) {
    // src → slow (40 ms of its own) → add: add's own time leaves out the slow node it pulled.
    g.addNode("test.Const", "src");
    g.addNode("test.Slow", "slow");
    g.addNode("test.Add", "add");
    g.setParam("slow", "ms", 40);
    g.connect({"src", "envmap"}, {"slow", "envmap"});
    g.connect({"slow", "envmap"}, {"add", "a"});
    std::map<std::string, double> ms;
    EvalOptions opts;
    opts.timing = [&](const std::string& node, double t) { ms[node] += t; };
    const auto t0 = std::chrono::steady_clock::now();
    ev.evaluate(g.data(), "add", "envmap", 1, opts);
    const double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(ms.size(), 3u);
    EXPECT_GE(ms["slow"], 40.0);
    EXPECT_LT(ms["add"], 20.0);  // a 2² map sum, not the 40 ms upstream
    EXPECT_LE(ms["src"] + ms["slow"] + ms["add"], wall + 0.5);
    // After a change to add alone, only add runs and is reported.
    ms.clear();
    g.setParam("add", "gain", 2.0);
    ev.evaluate(g.data(), "add", "envmap", 1, opts);
    EXPECT_EQ(ms.size(), 1u);
    EXPECT_TRUE(ms.count("add"));
}

TEST_F(EvaluatorTest, EvaluatesOnlyWhatTheOutputDependsOn) {
    buildChains(g);
    const Rgb v = texel0(ev.evaluate(g.data(), "a2", "envmap", 1));
    EXPECT_EQ(v, Rgb(1, 2, 3));
    EXPECT_EQ(runs()["c1"], 1);
    EXPECT_EQ(runs()["a1"], 1);
    EXPECT_EQ(runs()["a2"], 1);
    EXPECT_EQ(runs()["c2"], 0);
    EXPECT_EQ(runs()["a3"], 0);
}

TEST_F(EvaluatorTest, AParameterChangeRecomputesExactlyTheNodesDownstream) {
    buildChains(g);
    ev.evaluate(g.data(), "a2", "envmap", 1);
    ev.evaluate(g.data(), "a3", "envmap", 1);
    runs().reset();
    g.setParam("a1", "gain", 3.0);
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "a2", "envmap", 1)), Rgb(3, 6, 9));
    EXPECT_EQ(runs()["a1"], 1);
    EXPECT_EQ(runs()["a2"], 1);
    EXPECT_EQ(runs().total(), 2);  // c1 upstream and the other chain were not touched
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "a3", "envmap", 1)), Rgb(5, 10, 15));
    EXPECT_EQ(runs().total(), 2);
    // The graph says what the change made stale.
    EXPECT_EQ(g.data().downstreamOf("a1"), (std::vector<std::string>{"a1", "a2"}));
}

TEST_F(EvaluatorTest, ChangingAValueAndChangingItBackHitsTheCache) {
    buildChains(g);
    ev.evaluate(g.data(), "a2", "envmap", 1);
    const uint64_t before = ev.cacheKey(g.data(), "a2", 1);
    g.setParam("a1", "gain", 2.0);
    ev.evaluate(g.data(), "a2", "envmap", 1);
    EXPECT_NE(ev.cacheKey(g.data(), "a2", 1), before);
    g.setParam("a1", "gain", 1.0);
    EXPECT_EQ(ev.cacheKey(g.data(), "a2", 1), before);
    EXPECT_TRUE(ev.isCached(g.data(), "a2", 1));
    runs().reset();
    const uint64_t hits = ev.stats().hits;
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "a2", "envmap", 1)), Rgb(1, 2, 3));
    EXPECT_EQ(runs().total(), 0);
    EXPECT_EQ(ev.stats().hits, hits + 1);
}

TEST_F(EvaluatorTest, RewiringChangesTheKeyAndUnwiringBackRestoresIt) {
    buildChains(g);
    const uint64_t k = ev.cacheKey(g.data(), "a2", 1);
    g.connect({"c2", "envmap"}, {"a2", "b"});
    EXPECT_NE(ev.cacheKey(g.data(), "a2", 1), k);
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "a2", "envmap", 1)), Rgb(6, 12, 18));
    g.disconnect({"a2", "b"});
    EXPECT_EQ(ev.cacheKey(g.data(), "a2", 1), k);
}

TEST_F(EvaluatorTest, KeysCoverParameterValuesAtTheFrameNotTheFrame) {
    // gain holds 2 from frame 0 to 10 (step), then 4: frames 3 and 7 share one result.
    buildChains(g);
    g.setParam("a1", "gain", Param::animated({{0, 2.0, Interp::Step}, {10, 4.0, Interp::Linear}}));
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "a2", "envmap", 3)), Rgb(2, 4, 6));
    runs().reset();
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "a2", "envmap", 7)), Rgb(2, 4, 6));
    EXPECT_EQ(runs().total(), 0);
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "a2", "envmap", 12)), Rgb(4, 8, 12));
    EXPECT_EQ(runs()["a1"], 1);
    EXPECT_EQ(runs()["c1"], 0);  // c1 has no animation: its one result serves every frame
}

TEST_F(EvaluatorTest, AFailingNodeIsNamedAndOthersStillEvaluate) {
    buildChains(g);
    g.addNode("test.Fail", "select1");
    g.setParam("select1", "message", std::string("no strokes"));
    g.connect({"c1", "envmap"}, {"select1", "envmap"});
    g.addNode("test.Add", "after");
    g.connect({"select1", "envmap"}, {"after", "a"});
    try {
        ev.evaluate(g.data(), "after", "envmap", 1);
        FAIL() << "no error";
    } catch (const NodeError& e) {
        EXPECT_EQ(e.nodeId(), "select1");  // the node that failed, not the one asked for
        EXPECT_STREQ(e.what(), "node 'select1': no strokes");
    }
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "a3", "envmap", 1)), Rgb(5, 10, 15));
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "a2", "envmap", 1)), Rgb(1, 2, 3));  // shares c1 with the failure
    // Failures are not cached: once fixed, it runs again and succeeds.
    g.setParam("select1", "fail", false);
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "after", "envmap", 1)), Rgb(1, 2, 3));
    EXPECT_EQ(runs()["select1"], 2);
    EXPECT_EQ(ev.stats().failures, 1u);
}

TEST_F(EvaluatorTest, AnUnconnectedRequiredInputIsTheNodesError) {
    g.addNode("test.Add", "lonely");
    try {
        ev.evaluate(g.data(), "lonely", "envmap", 1);
        FAIL();
    } catch (const NodeError& e) {
        EXPECT_STREQ(e.what(), "node 'lonely': input 'a' is not connected");
    }
    EXPECT_EQ(runs()["lonely"], 0);
}

TEST_F(EvaluatorTest, UnknownNodesAndPortsAreErrors) {
    buildChains(g);
    try {
        ev.evaluate(g.data(), "a2", "evnmap", 1);
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "node 'a2': test.Add has no output 'evnmap' (did you mean 'envmap'?)");
    }
    EXPECT_THROW(ev.evaluate(g.data(), "zz", "envmap", 1), Error);
}

TEST_F(EvaluatorTest, AHandMadeCycleIsAnErrorNotARecursion) {
    buildChains(g);
    GraphData d = g.data();
    d.inputs[{"a1", "b"}] = {"a2", "envmap"};
    try {
        ev.evaluate(d, "a2", "envmap", 1);
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "node 'a2': the graph has a cycle through this node");
    }
    EXPECT_EQ(runs().total(), 0);
}

TEST_F(EvaluatorTest, TheBudgetEvictsTheLeastRecentlyUsed) {
    for (int i = 1; i <= 3; ++i) {
        const std::string id = "c" + std::to_string(i);
        g.addNode("test.Const", id);
        g.setParam(id, "value", double(i));
    }
    const size_t one = ev.evaluate(g.data(), "c1", "envmap", 1)->sizeBytes();
    ev.clearCache();
    runs().reset();
    ev.setBudget(2 * one + one / 2);  // room for two results
    ev.evaluate(g.data(), "c1", "envmap", 1);
    ev.evaluate(g.data(), "c2", "envmap", 1);
    ev.evaluate(g.data(), "c1", "envmap", 1);  // c1 is now more recent than c2
    ev.evaluate(g.data(), "c3", "envmap", 1);  // evicts c2
    EXPECT_EQ(ev.stats().evictions, 1u);
    EXPECT_EQ(ev.stats().entries, 2u);
    EXPECT_LE(ev.stats().bytes, ev.budget());
    EXPECT_TRUE(ev.isCached(g.data(), "c1", 1));
    EXPECT_FALSE(ev.isCached(g.data(), "c2", 1));
    EXPECT_TRUE(ev.isCached(g.data(), "c3", 1));
    ev.evaluate(g.data(), "c2", "envmap", 1);
    EXPECT_EQ(runs()["c2"], 2);
    EXPECT_EQ(runs()["c1"], 1);
    // A result larger than the whole budget is computed but not kept.
    ev.setBudget(one / 2);
    EXPECT_EQ(ev.stats().entries, 0u);
    ev.evaluate(g.data(), "c1", "envmap", 1);
    EXPECT_EQ(ev.stats().entries, 0u);
}

TEST_F(EvaluatorTest, SinksRunEveryTimeTheyAreAsked) {
    buildChains(g);
    g.addNode("test.Sink", "out");
    g.connect({"a1", "envmap"}, {"out", "envmap"});
    EXPECT_TRUE(ev.evaluateNode(g.data(), "out", 1)->empty());
    ev.evaluateNode(g.data(), "out", 1);
    EXPECT_EQ(runs()["out"], 2);
    EXPECT_EQ(runs()["a1"], 1);  // its input is cached as usual
}

TEST_F(EvaluatorTest, ConcurrentEvaluationsMatchSerialOnes) {
    // Eight chains of two nodes over one shared source, evaluated in different orders by
    // four threads at once, on a shared evaluator; compared to a serial evaluation.
    g.addNode("test.Const", "src");
    std::vector<std::string> outs;
    for (int i = 0; i < 8; ++i) {
        const std::string a = "x" + std::to_string(i), b = "y" + std::to_string(i);
        g.addNode("test.Slow", a);
        g.setParam(a, "ms", 1 + i);  // distinct: identical nodes would share one result
        g.addNode("test.Add", b);
        g.setParam(b, "gain", 1.0 + i);
        g.connect({"src", "envmap"}, {a, "envmap"});
        g.connect({a, "envmap"}, {b, "a"});
        if (i > 0) g.connect({"y" + std::to_string(i - 1), "envmap"}, {b, "b"});
        outs.push_back(b);
    }
    Evaluator serial;
    std::vector<Rgb> want;
    for (const std::string& o : outs) want.push_back(texel0(serial.evaluate(g.data(), o, "envmap", 1)));
    runs().reset();

    auto snap = g.snapshot();
    std::vector<std::vector<Rgb>> got(4, std::vector<Rgb>(outs.size()));
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (size_t k = 0; k < outs.size(); ++k) {
                const size_t i = (t % 2 == 0) ? k : outs.size() - 1 - k;
                got[size_t(t)][i] = texel0(ev.evaluate(*snap, outs[i], "envmap", 1));
            }
        });
    for (auto& th : threads) th.join();
    for (int t = 0; t < 4; ++t)
        for (size_t i = 0; i < outs.size(); ++i) EXPECT_EQ(got[size_t(t)][i], want[i]) << t << " " << outs[i];
    // Every node ran once, however many threads asked for it.
    EXPECT_EQ(runs()["src"], 1);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(runs()["x" + std::to_string(i)], 1) << i;
}

TEST_F(EvaluatorTest, ANodeTwoThreadsNeedAtOnceIsComputedOnce) {
    g.addNode("test.Const", "src");
    g.addNode("test.Slow", "slow");
    g.setParam("slow", "ms", 100);
    g.connect({"src", "envmap"}, {"slow", "envmap"});
    std::barrier sync(2);
    std::vector<Rgb> got(2);
    std::vector<std::thread> threads;
    for (int t = 0; t < 2; ++t)
        threads.emplace_back([&, t] {
            sync.arrive_and_wait();
            got[size_t(t)] = texel0(ev.evaluate(g.data(), "slow", "envmap", 1));
        });
    for (auto& th : threads) th.join();
    EXPECT_EQ(runs()["slow"], 1);
    EXPECT_EQ(got[0], Rgb(1, 2, 3));
    EXPECT_EQ(got[1], Rgb(1, 2, 3));
    EXPECT_EQ(ev.stats().waits, 1u);
}

TEST_F(EvaluatorTest, WarningsComeBackWithCachedResultsUpstreamOnesIncluded) {
    // c → w1 (warns) → a → w2 (warns): every evaluation of a reports w1's warning, and of
    // w2 both, whether the nodes ran or came from the cache.
    g.addNode("test.Const", "c");
    g.addNode("test.Warn", "w1");
    g.addNode("test.Add", "a");
    g.addNode("test.Warn", "w2");
    g.setParam("w1", "message", std::string("first"));
    g.setParam("w2", "message", std::string("second"));
    g.connect({"c", "envmap"}, {"w1", "envmap"});
    g.connect({"w1", "envmap"}, {"a", "a"});
    g.connect({"a", "envmap"}, {"w2", "envmap"});
    using Seen = std::vector<std::pair<std::string, std::string>>;
    auto warningsOf = [&](const char* node) {
        Seen seen;
        EvalOptions opts;
        opts.warning = [&](const std::string& n, const std::string& m) { seen.emplace_back(n, m); };
        ev.evaluate(g.data(), node, "envmap", 1, opts);
        std::sort(seen.begin(), seen.end());  // the order nodes warn in is theirs
        return seen;
    };
    EXPECT_EQ(warningsOf("a"), (Seen{{"w1", "first"}}));
    EXPECT_EQ(runs()["w1"], 1);
    EXPECT_EQ(warningsOf("a"), (Seen{{"w1", "first"}}));  // a from the cache
    EXPECT_EQ(warningsOf("w2"), (Seen{{"w1", "first"}, {"w2", "second"}}));
    EXPECT_EQ(warningsOf("w2"), (Seen{{"w1", "first"}, {"w2", "second"}}));
    EXPECT_EQ(runs()["w1"], 1);
    EXPECT_EQ(runs()["w2"], 1);
    // A change below w1 that silences nothing: a re-runs, w1's warning still comes (cached w1).
    g.setParam("a", "gain", 2.0);
    EXPECT_EQ(warningsOf("w2"), (Seen{{"w1", "first"}, {"w2", "second"}}));
    // A node that no longer warns is not reported from an old result.
    g.disconnect({"a", "a"});
    g.connect({"c", "envmap"}, {"a", "a"});
    EXPECT_EQ(warningsOf("w2"), (Seen{{"w2", "second"}}));
}

TEST_F(EvaluatorTest, ProgressNamesTheStepItIsOf) {
    g.addNode("test.Const", "src");
    g.addNode("test.Slow", "slow");
    g.setParam("slow", "ms", 5);
    g.connect({"src", "envmap"}, {"slow", "envmap"});
    std::vector<std::pair<std::string, std::string>> steps;
    int reports = 0;
    EvalOptions opts;
    opts.step = [&](const std::string& node, const std::string& step) { steps.emplace_back(node, step); };
    opts.progress = [&](const std::string&, double) {
        EXPECT_EQ(steps.size(), 1u);  // the step is named before its first report
        ++reports;
    };
    ev.evaluate(g.data(), "slow", "envmap", 1, opts);
    EXPECT_EQ(steps, (std::vector<std::pair<std::string, std::string>>{{"slow", "slow work"}}));
    EXPECT_GT(reports, 0);
}

TEST_F(EvaluatorTest, CancellationStopsALongNodeAndNothingIsCached) {
    g.addNode("test.Const", "src");
    g.addNode("test.Slow", "slow");
    g.setParam("slow", "ms", 20000);
    g.connect({"src", "envmap"}, {"slow", "envmap"});
    CancelToken token;
    EvalOptions opts;
    opts.cancel = &token;
    double lastProgress = -1;
    opts.progress = [&](const std::string& node, double f) {
        EXPECT_EQ(node, "slow");
        lastProgress = f;
    };
    std::thread canceller([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        token.cancel();
    });
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_THROW(ev.evaluate(g.data(), "slow", "envmap", 1, opts), Cancelled);
    canceller.join();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
    EXPECT_GT(lastProgress, 0.0);
    EXPECT_LT(lastProgress, 1.0);
    EXPECT_FALSE(ev.isCached(g.data(), "slow", 1));
    EXPECT_TRUE(ev.isCached(g.data(), "src", 1));  // finished before the cancel: kept
    // Cancelled before anything runs: no node starts.
    runs().reset();
    EXPECT_THROW(ev.evaluate(g.data(), "slow", "envmap", 1, opts), Cancelled);
    EXPECT_EQ(runs().total(), 0);
}

TEST_F(EvaluatorTest, AWaiterWhoseComputerIsCancelledComputesItself) {
    g.addNode("test.Const", "src");
    g.addNode("test.Slow", "slow");
    g.setParam("slow", "ms", 300);
    g.connect({"src", "envmap"}, {"slow", "envmap"});
    CancelToken token;
    EvalOptions cancellable;
    cancellable.cancel = &token;
    std::thread first([&] { EXPECT_THROW(ev.evaluate(g.data(), "slow", "envmap", 1, cancellable), Cancelled); });
    while (runs()["slow"] == 0) std::this_thread::yield();
    std::thread second([&] { EXPECT_EQ(texel0(ev.evaluate(g.data(), "slow", "envmap", 1)), Rgb(1, 2, 3)); });
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    token.cancel();
    first.join();
    second.join();
    EXPECT_EQ(runs()["slow"], 2);
    EXPECT_TRUE(ev.isCached(g.data(), "slow", 1));
}

TEST_F(EvaluatorTest, SnapshotsAreUnaffectedByLaterEdits) {
    buildChains(g);
    auto snap = g.snapshot();
    g.setParam("a1", "gain", 10.0);
    g.removeNode("a2");
    EXPECT_EQ(texel0(ev.evaluate(*snap, "a2", "envmap", 1)), Rgb(1, 2, 3));
    EXPECT_EQ(texel0(ev.evaluate(g.data(), "a1", "envmap", 1)), Rgb(10, 20, 30));
}

TEST(SharedResources, MadeOnceWhileAliveAndAgainAfter) {
    SharedResources res;
    std::atomic<int> made{0};
    auto make = [&] {
        ++made;
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        return std::make_shared<const int>(42);
    };
    std::vector<std::shared_ptr<const int>> held(4);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) threads.emplace_back([&, t] { held[size_t(t)] = res.acquire<int>(7, make); });
    for (auto& th : threads) th.join();
    EXPECT_EQ(made.load(), 1);
    for (auto& h : held) EXPECT_EQ(h.get(), held[0].get());
    EXPECT_EQ(res.liveCount(), 1u);
    held.clear();  // the owners let go: the next request makes it again
    EXPECT_EQ(res.liveCount(), 0u);
    auto again = res.acquire<int>(7, make);
    EXPECT_EQ(made.load(), 2);
    // A failing maker reaches the caller and is retried next time.
    EXPECT_THROW(res.acquire<int>(8, []() -> std::shared_ptr<const int> { throw Error("no transport"); }), Error);
    EXPECT_EQ(*res.acquire<int>(8, [] { return std::make_shared<const int>(1); }), 1);
}

TEST(SharedResources, AWaiterMakesTheResourceItselfWhenTheMakersCallerIsCancelled) {
    // A preview starts the scene's transport and is cancelled; a render job waiting for the
    // same transport must not see that cancellation: it makes the resource itself.
    SharedResources res;
    std::atomic<bool> waiterIn{false};
    std::thread maker([&] {
        EXPECT_THROW(res.acquire<int>(9,
                                      [&]() -> std::shared_ptr<const int> {
                                          while (!waiterIn) std::this_thread::sleep_for(std::chrono::milliseconds(1));
                                          std::this_thread::sleep_for(std::chrono::milliseconds(20));
                                          throw Cancelled();
                                      }),
                     Cancelled);
    });
    while (res.makeCount() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    int madeByWaiter = 0;
    waiterIn = true;
    auto v = res.acquire<int>(9, [&] {
        ++madeByWaiter;
        return std::make_shared<const int>(5);
    });
    maker.join();
    EXPECT_EQ(*v, 5);
    EXPECT_EQ(madeByWaiter, 1);
    EXPECT_EQ(res.makeCount(), 2u);
}

}  // namespace
}  // namespace envy::nodes
