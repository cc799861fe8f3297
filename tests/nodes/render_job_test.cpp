// nodes/render_job: the frame loop of `render GRAPH` and the Render… dialog — every frame of
// the range, failures reported once, cancellation, and a job beside a preview on one evaluator.
#include "nodes/render_job.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "nodes/preview_session.h"
#include "test_types.h"

namespace envy::nodes {
namespace {

using testing::runs;
using testing::testRegistry;

/// src → slow → sink1 and src → fail → sink2; the sinks are what a render evaluates.
class RenderJobTest : public ::testing::Test {
protected:
    RenderJobTest() : g(testRegistry()) {
        runs().reset();
        g.addNode("test.Const", "src");
        g.addNode("test.Slow", "slow");
        g.addNode("test.Sink", "sink1");
        g.addNode("test.Fail", "fail");
        g.addNode("test.Sink", "sink2");
        g.setParam("slow", "ms", 2);
        g.connect({"src", "envmap"}, {"slow", "envmap"});
        g.connect({"slow", "envmap"}, {"sink1", "envmap"});
        g.connect({"src", "envmap"}, {"fail", "envmap"});
        g.connect({"fail", "envmap"}, {"sink2", "envmap"});
    }
    Graph g;
    Evaluator ev;
};

TEST_F(RenderJobTest, EveryFrameEvaluatesEveryTargetAndAFailureIsReportedOnce) {
    EXPECT_EQ(renderTargets(g.data()), (std::vector<std::string>{"sink1", "sink2"}));
    std::vector<FrameResult> frames;
    std::vector<std::string> errors;
    RenderCallbacks cb;
    cb.frameDone = [&](const FrameResult& r) { frames.push_back(r); };
    cb.error = [&](const std::string& node, const std::string& message) { errors.push_back(node + "|" + message); };
    const RenderSummary s = renderFrames(ev, g.data(), RenderSettings{{2, 4}, {}}, cb);
    ASSERT_EQ(frames.size(), 3u);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(frames[size_t(i)].frame, 2 + i);
        EXPECT_EQ(frames[size_t(i)].index, i + 1);
        EXPECT_EQ(frames[size_t(i)].count, 3);
        EXPECT_EQ(frames[size_t(i)].failed, (std::vector<std::string>{"sink2"}));
    }
    EXPECT_EQ(s.frames, 3);
    EXPECT_EQ(s.failures, 3);
    EXPECT_FALSE(s.cancelled);
    // The same failure on every frame is said once.
    EXPECT_EQ(errors, (std::vector<std::string>{"fail|node 'fail': boom"}));
    // Sinks are not cached: each ran once per frame; the time-independent upstream once.
    EXPECT_EQ(runs()["sink1"], 3);
    EXPECT_EQ(runs()["slow"], 1);
    EXPECT_EQ(describeFrame(frames[0]).rfind("frame 2 (1/3) in ", 0), 0u);
    EXPECT_NE(describeFrame(frames[0]).find("wrote nothing; failed: sink2"), std::string::npos);
    EXPECT_THROW(renderFrames(ev, g.data(), RenderSettings{{1, 1}, {"nope"}}, cb), Error);
}

TEST_F(RenderJobTest, AJobCancelledMidFrameStopsAndAPreviewOnTheSameEvaluatorIsUntouched) {
    g.setParam("slow", "ms", 20000);
    g.disconnect({"sink2", "envmap"});
    g.removeNode("sink2");
    std::mutex mu;
    std::condition_variable cv;
    bool started = false, done = false;
    RenderSummary summary;
    RenderCallbacks cb;
    cb.progress = [&](int frame, const ProgressReport& r) {
        EXPECT_EQ(frame, 1);
        EXPECT_EQ(r.node, "slow");
        EXPECT_EQ(r.step, "slow work");
        std::lock_guard lock(mu);
        started = true;
        cv.notify_all();
    };
    RenderJob job(ev, g.snapshot(), RenderSettings{{1, 5}, {}}, cb, [&](const RenderSummary& s, const std::string& error) {
        EXPECT_EQ(error, "");
        std::lock_guard lock(mu);
        summary = s;
        done = true;
        cv.notify_all();
    });
    {
        std::unique_lock lock(mu);
        ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] { return started; }));
    }
    // Meanwhile the user looks at another output: the job does not block it.
    std::string lastError = "none yet";
    PreviewSession preview(ev, [&](const PreviewResult& r) { lastError = r.error; });
    preview.request({g.snapshot(), g.revision(), "fail", "envmap", 3});
    g.setParam("fail", "fail", false);
    preview.request({g.snapshot(), g.revision(), "fail", "envmap", 3});
    preview.waitIdle();
    EXPECT_EQ(lastError, "");
    EXPECT_FALSE(job.finished());
    job.cancel();
    std::unique_lock lock(mu);
    ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] { return done; }));
    EXPECT_TRUE(summary.cancelled);
    EXPECT_EQ(summary.frames, 0);
    EXPECT_FALSE(ev.isCached(g.data(), "slow", 1));
}

}  // namespace
}  // namespace envy::nodes
