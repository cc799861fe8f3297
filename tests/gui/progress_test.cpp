// Long work in the GUI (docs/gui.md, "Progress and messages", "Render…"): the progress bar
// with step and time left, Cancel, the stale image, the old error going when a fixed graph
// re-evaluates, warning badges and the Messages panel, and the Render… dialog — on the real
// main window, offscreen. A "slow" scene (the tiny scene at 256², 9 spp) precomputes for
// long enough to be watched and cancelled; the tiny one answers at once.
#include <gtest/gtest.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QRegularExpression>
#include <QSpinBox>
#include <QThread>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "app/gui/document.h"
#include "app/gui/eval_feedback.h"
#include "app/gui/graph_view.h"
#include "app/gui/main_window.h"
#include "app/gui/messages_panel.h"
#include "app/gui/progress_bar.h"
#include "app/gui/render_dialog.h"
#include "app/gui/viewer.h"
#include "tests/gui/event_wait.h"
#include "tests/nodes/tiny_scene.h"

namespace envy::gui {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace envy::nodes;

/// env, scene → sel → contrast → render → png (a WriteImage of frame.####.png).
json graphJson(const fs::path& dir, const std::string& sceneFile, double alpha) {
    return {{"format", "envylight-graph"},
            {"version", 1},
            {"frames", {{"start", 1}, {"end", 3}}},
            {"nodes",
             {{{"id", "scene"}, {"type", "envy.Scene"}, {"params", {{"file", sceneFile}, {"cache_dir", "cache"}}}},
              {{"id", "env"}, {"type", "envy.EnvMap"}, {"params", {{"file", "sky.exr"}, {"face_res", 8}}}},
              {{"id", "sel"}, {"type", "envy.Select"},
               {"params", {{"strokes", testing::tinyShadowStrokes(dir)}, {"kind", "shadow"}}}},
              {{"id", "contrast"}, {"type", "envy.Contrast"}, {"params", {{"alpha", alpha}}}},
              {{"id", "render"}, {"type", "envy.Render"}, {"params", {{"terms", 96}}}},
              {{"id", "png"}, {"type", "envy.WriteImage"}, {"params", {{"file", "out/frame.####.png"}}}}}},
            {"connections",
             {{{"from", "env.envmap"}, {"to", "sel.envmap"}},
              {{"from", "scene.scene"}, {"to", "sel.scene"}},
              {{"from", "scene.scene"}, {"to", "render.scene"}},
              {{"from", "sel.layers"}, {"to", "contrast.layers"}},
              {{"from", "contrast.layers"}, {"to", "render.layers"}},
              {{"from", "render.image"}, {"to", "png.image"}}}}};
}

class ProgressTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("envy-gui-progress-" + std::to_string(::getpid()));
        fs::create_directories(dir_);
        testing::writeTinySceneAndSky(dir_);
        // The same scene, slow to precompute: 256² pixels, 9 samples each, a 6·8² light.
        json slow = json::parse(std::ifstream(dir_ / "tiny.scene.json"));
        slow["camera"]["width"] = slow["camera"]["height"] = 256;
        slow["transport"] = {{"light_face_res", 8}, {"samples_per_pixel", 9}};
        std::ofstream(dir_ / "slow.scene.json") << slow.dump(2);
        std::ofstream(dir_ / "graph.envy") << graphJson(dir_, "tiny.scene.json", 1.0).dump(2);
        std::ofstream(dir_ / "slow.envy") << graphJson(dir_, "slow.scene.json", 1.0).dump(2);
        std::ofstream(dir_ / "broken.envy") << graphJson(dir_, "missing.scene.json", 1.0).dump(2);
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    void SetUp() override {
        fs::remove_all(dir_ / "cache");
        fs::remove_all(dir_ / "out");
        w_ = std::make_unique<MainWindow>();
        w_->show();
    }
    void TearDown() override { w_.reset(); }
    static QString path(const std::string& name) { return QString::fromStdString((dir_ / name).string()); }
    Graph& graph() { return w_->document().graph(); }
    ProgressBar& bar() { return *w_->feedback().progressBar(); }
    bool waitForImage() {
        return waitFor([&] {
            return w_->shownRevision() == graph().revision() && !w_->preview().busy() && !w_->viewer().image().isNull() &&
                   w_->viewer().error().isEmpty();
        });
    }
    static size_t cacheFiles() {
        size_t n = 0;
        if (fs::exists(dir_ / "cache"))
            for (const auto& e : fs::directory_iterator(dir_ / "cache")) n += e.path().extension() == ".envt";
        return n;
    }

    static inline fs::path dir_;
    std::unique_ptr<MainWindow> w_;
};

TEST_F(ProgressTest, APrecomputeShowsItsStepAndTimeLeftAndCancelStopsIt) {
    // The empty window says there is nothing to view; opening a graph that precomputes must
    // not keep saying so: the text goes and the progress shows.
    ASSERT_TRUE(waitFor([&] { return w_->viewer().error().startsWith("Nothing to view"); }));
    ASSERT_TRUE(w_->openFile(path("slow.envy")));
    ASSERT_TRUE(waitFor([&] { return bar().text().contains("transport precompute"); })) << bar().text().toStdString();
    EXPECT_TRUE(w_->viewer().error().isEmpty()) << w_->viewer().error().toStdString();
    EXPECT_TRUE(w_->feedback().staleBadge()->isVisible());
    // The node that first needs the transport (the Select, pulled by the Render) computes it.
    EXPECT_TRUE(bar().text().contains(QRegularExpression("^(sel|render): transport precompute — \\d+%, ")))
        << bar().text().toStdString();
    // The estimate comes once 1 % and half a second are done.
    ASSERT_TRUE(waitFor([&] { return bar().text().contains(QRegularExpression("about .* left$|almost done$")); }))
        << bar().text().toStdString();
    EXPECT_GT(bar().permille(), 0);
    EXPECT_TRUE(bar().cancelButton()->isVisible());
    // Coarse to fine: the viewer shows the scene lit exactly as far as the transport goes.
    ASSERT_TRUE(waitFor([&] { return w_->feedback().staleBadge()->text().startsWith("Preview of the precompute so far"); }))
        << w_->feedback().staleBadge()->text().toStdString();
    const QImage partial = w_->viewer().image();
    EXPECT_EQ(partial.size(), QSize(256, 256));
    int lit = 0;
    for (int y = 0; y < partial.height(); y += 8)
        for (int x = 0; x < partial.width(); x += 8) lit += qGray(partial.pixel(x, y)) > 0;
    EXPECT_GT(lit, 32 * 32 / 2) << "the 8-grid covers the whole image early";
    bar().cancelButton()->click();
    ASSERT_TRUE(waitFor([&] { return !w_->preview().busy(); }, 5000));
    EXPECT_TRUE(bar().text().contains("cancelled")) << bar().text().toStdString();
    EXPECT_TRUE(bar().resumeButton()->isVisible());
    EXPECT_TRUE(w_->feedback().staleBadge()->text().contains("cancelled"));
    EXPECT_EQ(cacheFiles(), 0u);  // a cancelled precompute leaves no cache file
    // Evaluate starts it again.
    bar().resumeButton()->click();
    ASSERT_TRUE(waitFor([&] { return bar().text().contains("transport precompute"); }));
    bar().cancelButton()->click();
    ASSERT_TRUE(waitFor([&] { return !w_->preview().busy(); }, 5000));
}

TEST_F(ProgressTest, AnImageStaysMarkedStaleAndAFixedSceneReplacesTheOldError) {
    ASSERT_TRUE(w_->openFile(path("graph.envy")));
    ASSERT_TRUE(waitForImage()) << w_->viewer().error().toStdString();
    const QImage before = w_->viewer().image();
    EXPECT_FALSE(w_->feedback().staleBadge()->isVisible());
    // A scene that fails: its error and red mark.
    graph().setParam("scene", "file", std::string("missing.scene.json"));
    ASSERT_TRUE(waitFor([&] { return w_->shownRevision() == graph().revision() && !w_->viewer().error().isEmpty(); }));
    EXPECT_TRUE(w_->graphScene().nodeItem("scene")->failed());
    EXPECT_TRUE(w_->feedback().messages()->rows().join("\n").contains("error\tscene\t")) << w_->feedback().messages()->rows().join("\n").toStdString();
    // Fixed to the slow scene: while it precomputes the old error is gone; the last image
    // stays under the stale badge until the precompute's first partial image replaces it.
    graph().setParam("scene", "file", std::string("slow.scene.json"));
    ASSERT_TRUE(waitFor([&] { return w_->feedback().staleBadge()->isVisible(); }));
    EXPECT_TRUE(w_->viewer().error().isEmpty()) << w_->viewer().error().toStdString();
    const QString badge = w_->feedback().staleBadge()->text();
    if (badge.startsWith("Stale — ")) EXPECT_EQ(w_->viewer().image(), before);
    else EXPECT_TRUE(badge.startsWith("Preview of the precompute so far")) << badge.toStdString();
    ASSERT_TRUE(waitFor([&] { return w_->feedback().staleBadge()->text().startsWith("Preview of the precompute so far"); }));
    EXPECT_EQ(w_->viewer().image().size(), QSize(256, 256));
    w_->feedback().cancel();
    ASSERT_TRUE(waitFor([&] { return !w_->preview().busy(); }, 5000));
}

TEST_F(ProgressTest, WarningsShowOnTheNodeAndInTheMessagesPanelCachedOrNot) {
    // α = 1000 asks for a background weight β below zero: Contrast clamps it and warns.
    ASSERT_TRUE(w_->openFile(path("graph.envy")));
    ASSERT_TRUE(waitForImage());
    EXPECT_TRUE(w_->graphScene().nodeItem("contrast")->warnings().isEmpty());
    graph().setParam("contrast", "alpha", 1000.0);
    ASSERT_TRUE(waitForImage());
    const QStringList warnings = w_->graphScene().nodeItem("contrast")->warnings();
    ASSERT_EQ(warnings.size(), 1);
    EXPECT_TRUE(w_->feedback().messages()->rows().contains("warning\tcontrast\t" + warnings[0]))
        << w_->feedback().messages()->rows().join("\n").toStdString();
    EXPECT_TRUE(w_->graphScene().nodeItem("render")->warnings().isEmpty());
    // Back and forth: the second α = 1000 comes from the cache and still warns.
    graph().setParam("contrast", "alpha", 1.0);
    ASSERT_TRUE(waitForImage());
    EXPECT_TRUE(w_->graphScene().nodeItem("contrast")->warnings().isEmpty());
    EXPECT_TRUE(w_->feedback().messages()->rows().isEmpty());
    graph().setParam("contrast", "alpha", 1000.0);
    ASSERT_TRUE(waitForImage());
    EXPECT_EQ(w_->graphScene().nodeItem("contrast")->warnings(), warnings);
}

TEST_F(ProgressTest, RenderWritesEveryFrameInTheBackgroundWhileTheUserWorks) {
    ASSERT_TRUE(w_->openFile(path("graph.envy")));
    ASSERT_TRUE(waitForImage());
    RenderDialog& d = w_->renderDialog();
    d.show();
    EXPECT_EQ(d.firstFrame().value(), 1);
    EXPECT_EQ(d.lastFrame().value(), 3);
    ASSERT_EQ(d.writers().count(), 1);
    EXPECT_EQ(d.writers().item(0)->checkState(), Qt::Checked);
    d.firstFrame().setValue(2);
    d.renderButton().click();
    EXPECT_TRUE(d.running());
    // The user goes on: another frame, another value; the viewer follows.
    w_->document().setFrame(1);
    graph().setParam("contrast", "alpha", 1.2);
    ASSERT_TRUE(waitFor([&] { return !d.running(); }));
    EXPECT_TRUE(waitForImage());
    EXPECT_TRUE(d.statusText().startsWith("Rendered 2 frames")) << d.statusText().toStdString() << "\n" << d.logText().toStdString();
    EXPECT_EQ(d.progressPermille(), 1000);
    EXPECT_FALSE(fs::exists(dir_ / "out/frame.0001.png"));
    for (const char* f : {"out/frame.0002.png", "out/frame.0003.png"}) {
        EXPECT_TRUE(fs::exists(dir_ / f)) << f;
        EXPECT_TRUE(d.logText().contains(QString::fromStdString((dir_ / f).string()))) << d.logText().toStdString();
    }
    EXPECT_TRUE(d.logText().contains("frame 2 (1/2) in "));
    // Nothing checked: refused with a reason.
    d.writers().item(0)->setCheckState(Qt::Unchecked);
    EXPECT_FALSE(d.start());
    EXPECT_TRUE(d.statusText().startsWith("Writers:"));
}

TEST_F(ProgressTest, ARenderCanBeCancelledAndAnOutputFolderTakesTheFiles) {
    // The viewer's precompute, cancelled: the render then computes the transport itself (had
    // it started while the viewer's ran, it would wait for that one instead).
    ASSERT_TRUE(w_->openFile(path("slow.envy")));
    ASSERT_TRUE(waitFor([&] { return bar().text().contains("transport precompute"); }));
    w_->feedback().cancel();
    ASSERT_TRUE(waitFor([&] { return !w_->preview().busy(); }, 5000));
    RenderDialog& d = w_->renderDialog();
    d.show();
    d.outputFolder().setText(path("elsewhere"));
    ASSERT_TRUE(d.start());
    ASSERT_TRUE(waitFor([&] { return d.statusText().contains("transport precompute"); })) << d.statusText().toStdString();
    EXPECT_TRUE(d.cancelButton().isEnabled());
    d.cancelButton().click();
    ASSERT_TRUE(waitFor([&] { return !d.running(); }, 10000));
    EXPECT_TRUE(d.statusText().startsWith("Cancelled after 0 of 3 frames")) << d.statusText().toStdString();
    EXPECT_EQ(cacheFiles(), 0u);
    // The tiny graph into the output folder: its relative path lands under it.
    ASSERT_TRUE(w_->openFile(path("graph.envy")));
    d.refresh();
    d.firstFrame().setValue(1);
    d.lastFrame().setValue(1);
    d.outputFolder().setText(path("elsewhere"));
    ASSERT_TRUE(d.start());
    ASSERT_TRUE(waitFor([&] { return !d.running(); }));
    EXPECT_TRUE(fs::exists(dir_ / "elsewhere/out/frame.0001.png")) << d.logText().toStdString();
    fs::remove_all(dir_ / "elsewhere");
}

}  // namespace
}  // namespace envy::gui
