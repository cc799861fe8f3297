// envylight-gui [GRAPH.envy] [--screenshot PNG …]: the node-graph editor (docs/gui.md).
#include <QApplication>
#include <QStatusBar>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "app/gui/gui_bench.h"
#include "app/gui/main_window.h"
#include "app/gui/screenshot.h"
#include "core/util/error.h"
#include "core/util/heap_reserve.h"
#include "nodes/gui_args.h"

namespace {

/// Whether Qt will find a display: a platform chosen by the user, or an X11/Wayland one.
bool haveDisplayOrPlatform(int argc, char** argv) {
    for (int i = 1; i < argc; ++i)
        if (std::strcmp(argv[i], "-platform") == 0) return true;
    auto set = [](const char* v) { return std::getenv(v) && *std::getenv(v); };
    return set("QT_QPA_PLATFORM") || set("DISPLAY") || set("WAYLAND_DISPLAY");
}

}  // namespace

int main(int argc, char** argv) {
    // --bench GRAPH (envylight bench's gui section, app/gui/gui_bench.h): its own arguments,
    // on the offscreen platform when there is no display.
    if (envy::gui::wantsBench(argc, argv)) {
        if (!haveDisplayOrPlatform(argc, argv)) qputenv("QT_QPA_PLATFORM", "offscreen");
        envy::HeapReserve::start();
        QApplication app(argc, argv);
        const int rc = envy::gui::runGuiBench(QApplication::arguments());
        envy::HeapReserve::stop();
        return rc;
    }
    // The command line first, without Qt: --help and a wrong argument need no display.
    envy::nodes::GuiArgs args;
    try {
        args = envy::nodes::parseGuiArgs(argc, argv);
    } catch (const envy::Error& e) {
        std::fprintf(stderr, "envylight-gui: error: %s\n", e.what());
        return 1;
    }
    if (args.help) {
        std::fputs(envy::nodes::guiUsage().c_str(), stdout);
        return 0;
    }
    if (!haveDisplayOrPlatform(argc, argv)) {
        if (args.screenshot.empty()) {
            std::fputs("envylight-gui: error: no display (DISPLAY is not set). Run it on a desktop or under "
                       "`xvfb-run -a envylight-gui …`; --screenshot works without one.\n",
                       stderr);
            return 1;
        }
        // A screenshot needs no screen: Qt's offscreen platform draws the same widgets.
        qputenv("QT_QPA_PLATFORM", "offscreen");
    }

    envy::HeapReserve::start();  // fresh previews come from touched memory (core/util/heap_reserve.h)
    QApplication app(argc, argv);
    QApplication::setApplicationName("envyLight");
    int rc = 0;
    {
        envy::gui::MainWindow w;
        if (!args.screenshot.empty()) {
            rc = envy::gui::runScreenshot(w, args);
        } else {
            w.rememberLayout();
            if (const QString why = envy::gui::applyStartArgs(w, args); !why.isEmpty()) {
                std::fprintf(stderr, "envylight-gui: %s\n", why.toLocal8Bit().constData());
                w.statusBar()->showMessage(why);  // a graph that failed to load also has its message box
            }
            w.show();
            rc = QApplication::exec();
        }
    }
    envy::HeapReserve::stop();
    return rc;
}
