// envylight-gui on a real X server (Xvfb, started by run_under_xvfb.sh) through Qt's xcb
// platform, once per test run: `envylight-gui GRAPH --screenshot PNG` run as a user runs it,
// and the PNG checked against the render an independent evaluation gives, at the place the
// same window on the same display draws it. Also: the offscreen fallback without a display,
// --help without a display, and the exit status of a failing graph.
#include <gtest/gtest.h>

#include <QApplication>
#include <QImage>
#include <QProcess>
#include <QProcessEnvironment>
#include <QSet>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "app/gui/document.h"
#include "app/gui/main_window.h"
#include "app/gui/screenshot.h"
#include "app/gui/viewer.h"
#include "tests/gui/tiny_gui_graph.h"

namespace envy::gui {
namespace {

namespace fs = std::filesystem;

struct GuiRun {
    int exitCode = -1;
    QString stderrText, stdoutText;
};

/// Runs envylight-gui with \p args in \p env (the test's own environment by default).
GuiRun runGui(const QStringList& args, QProcessEnvironment env = QProcessEnvironment::systemEnvironment()) {
    QProcess p;
    p.setProcessEnvironment(env);
    p.start(ENVY_GUI_BIN, args);
    EXPECT_TRUE(p.waitForFinished(120000)) << "envylight-gui did not finish";
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, QString::fromLocal8Bit(p.readAllStandardError()),
            QString::fromLocal8Bit(p.readAllStandardOutput())};
}

class XcbScreenshot : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("envy-xcb-" + std::to_string(::getpid()));
        testing::writeTinyGuiGraph(dir_);
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    static QString path(const std::string& name) { return QString::fromStdString((dir_ / name).string()); }
    static inline fs::path dir_;
};

TEST_F(XcbScreenshot, RunsOnTheRealXcbPlatform) {
    EXPECT_EQ(QGuiApplication::platformName(), "xcb");
    EXPECT_FALSE(qEnvironmentVariableIsEmpty("DISPLAY"));
}

TEST_F(XcbScreenshot, TheScreenshotOfATinyGraphShowsItsRenderAtTheExpectedSize) {
    const QString png = path("shot.png");
    const GuiRun r = runGui({path("graph.envy"), "--screenshot", png, "--size", "900x640", "-platform", "xcb"});
    ASSERT_EQ(r.exitCode, 0) << r.stderrText.toStdString();
    QImage shot(png);
    ASSERT_FALSE(shot.isNull());
    EXPECT_EQ(shot.size(), QSize(900, 640));
    // Not blank: a window of text, widgets and an image has many colours.
    QSet<QRgb> colours;
    for (int y = 0; y < shot.height(); y += 3)
        for (int x = 0; x < shot.width(); x += 3) colours.insert(shot.pixel(x, y));
    EXPECT_GT(colours.size(), 50);

    // The same window on the same display, here: where its viewer draws each render pixel,
    // the screenshot has that pixel of the independently evaluated render.
    MainWindow same;
    nodes::GuiArgs args;
    args.graph = path("graph.envy").toStdString();
    args.width = 900;
    args.height = 640;
    ASSERT_EQ(applyStartArgs(same, args), "");
    QString error;
    ASSERT_FALSE(captureWhenSettled(same, &error).isNull()) << error.toStdString();
    nodes::Evaluator ev;
    auto img = nodes::valueAs<nodes::ImageValue>(ev.evaluate(same.document().graph().data(), "render", "image", 1));
    ASSERT_TRUE(img);
    const QImage expected = toDisplayImage(img->image(), DisplayTransform(DisplaySettings{}));
    ASSERT_EQ(expected.size(), QSize(24, 24));
    const Viewer& v = same.viewer();
    int matching = 0;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
            const QPoint at = v.mapTo(&same, v.toWidget(QPointF(x + 0.5, y + 0.5)).toPoint());
            matching += shot.pixel(at) == expected.pixel(x, y);
        }
    EXPECT_EQ(matching, 24 * 24);
    EXPECT_NE(expected.pixel(12, 8), expected.pixel(1, 23));  // the lit sphere is not the ground
}

TEST_F(XcbScreenshot, AFailingGraphExitsTwoWithTheErrorOnStderr) {
    std::string text;
    {
        std::ifstream in(dir_ / "graph.envy");
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    const size_t at = text.find("\"sky.exr\"");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 9, "\"missing.exr\"");
    std::ofstream(dir_ / "failing.envy") << text;
    const GuiRun r = runGui({path("failing.envy"), "--screenshot", path("failing.png")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.stderrText.contains("node 'env'")) << r.stderrText.toStdString();
    EXPECT_TRUE(r.stderrText.contains("missing.exr")) << r.stderrText.toStdString();
    EXPECT_FALSE(fs::exists(dir_ / "failing.png"));
}

TEST_F(XcbScreenshot, WithoutADisplayHelpWorksAndAScreenshotFallsBackToOffscreen) {
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    for (const char* v : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}) env.remove(v);
    const GuiRun help = runGui({"--help"}, env);
    EXPECT_EQ(help.exitCode, 0) << help.stderrText.toStdString();
    EXPECT_TRUE(help.stdoutText.startsWith("usage: envylight-gui")) << help.stdoutText.toStdString();
    const GuiRun shot = runGui({path("graph.envy"), "--screenshot", path("offscreen.png"), "--size", "640x480"}, env);
    ASSERT_EQ(shot.exitCode, 0) << shot.stderrText.toStdString();
    EXPECT_EQ(QImage(path("offscreen.png")).size(), QSize(640, 480));
    // --scale: the same window, downscaled (what docs/images/ are made with).
    const GuiRun half = runGui({path("graph.envy"), "--screenshot", path("half.png"), "--size", "640x480", "--scale", "0.5"}, env);
    ASSERT_EQ(half.exitCode, 0) << half.stderrText.toStdString();
    EXPECT_EQ(QImage(path("half.png")).size(), QSize(320, 240));
    const GuiRun interactive = runGui({path("graph.envy")}, env);
    EXPECT_EQ(interactive.exitCode, 1);
    EXPECT_TRUE(interactive.stderrText.contains("no display")) << interactive.stderrText.toStdString();
}

}  // namespace
}  // namespace envy::gui

int main(int argc, char** argv) {
    // The real X11 platform: this test exists to run it (run_under_xvfb.sh gives a display).
    qputenv("QT_QPA_PLATFORM", "xcb");
    QApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
