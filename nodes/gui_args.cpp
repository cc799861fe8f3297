#include "nodes/gui_args.h"

#include <cstdlib>
#include <set>

#include "core/util/error.h"

namespace envy::nodes {

namespace {

/// Qt's command-line options that take a value (QGuiApplication and QApplication docs).
const std::set<std::string> kQtOptionsWithValue = {"-platform", "-platformpluginpath", "-platformtheme", "-plugin",
                                                   "-qwindowgeometry", "-qwindowicon", "-qwindowtitle", "-display",
                                                   "-style", "-stylesheet", "-session", "-geometry", "-title"};

/// A whole decimal integer in [lo, hi], else nullopt.
std::optional<int> wholeNumber(const std::string& s, long lo, long hi) {
    if (s.empty()) return std::nullopt;
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (*end != '\0' || v < lo || v > hi) return std::nullopt;
    return int(v);
}

}  // namespace

GuiArgs parseGuiArgs(int argc, const char* const* argv) {
    GuiArgs a;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw Error(arg, "needs a value (see --help)");
            return argv[++i];
        };
        if (arg == "-h" || arg == "--help") {
            a.help = true;
        } else if (arg == "--screenshot") {
            a.screenshot = value();
            if (a.screenshot.empty()) throw Error(arg, "needs a file name");
        } else if (arg == "--size") {
            const std::string v = value();
            const size_t x = v.find('x');
            const auto w = x == std::string::npos ? std::nullopt : wholeNumber(v.substr(0, x), 64, 16384);
            const auto h = x == std::string::npos ? std::nullopt : wholeNumber(v.substr(x + 1), 64, 16384);
            if (!w || !h) throw Error(arg, "'" + v + "' is not WxH with W and H whole numbers of pixels in [64, 16384]");
            a.width = *w;
            a.height = *h;
        } else if (arg == "--scale") {
            const std::string v = value();
            char* end = nullptr;
            a.scale = std::strtod(v.c_str(), &end);
            if (v.empty() || *end != '\0' || !(a.scale > 0.0 && a.scale <= 1.0))
                throw Error(arg, "'" + v + "' is not a factor in (0, 1]");
        } else if (arg == "--frame") {
            const std::string v = value();
            a.frame = wholeNumber(v, -1000000000L, 1000000000L);
            if (!a.frame) throw Error(arg, "'" + v + "' is not a whole frame number");
        } else if (arg == "--view") {
            a.viewNode = value();
            if (a.viewNode.empty()) throw Error(arg, "needs a node id");
        } else if (arg == "--select") {
            a.selectNode = value();
            if (a.selectNode.empty()) throw Error(arg, "needs a node id");
        } else if (arg == "--map-view") {
            a.mapView = value();
            if (a.mapView != "latlong" && a.mapView != "hemispheres")
                throw Error(arg, "'" + a.mapView + "' is not one of latlong, hemispheres");
        } else if (arg == "--layer") {
            a.layer = value();
            if (a.layer != "fg" && a.layer != "bg" && a.layer != "sum") throw Error(arg, "'" + a.layer + "' is not one of fg, bg, sum");
        } else if (arg.size() > 1 && arg[0] == '-' && arg[1] == '-') {
            throw Error(arg, "unknown option (see --help)");
        } else if (arg.size() > 1 && arg[0] == '-') {
            if (kQtOptionsWithValue.count(arg)) ++i;  // Qt's, with its value: QApplication reads them
        } else if (a.graph.empty()) {
            a.graph = arg;
        } else {
            throw Error(arg, "a second graph file; envylight-gui opens one (already given: " + a.graph + ")");
        }
    }
    return a;
}

std::string guiUsage() {
    return "usage: envylight-gui [GRAPH.envy] [options]\n"
           "\n"
           "The envyLight node-graph editor (docs/gui.md).\n"
           "\n"
           "options:\n"
           "  --screenshot PNG   open GRAPH, wait for the first complete evaluation (the scene's\n"
           "                     transport precompute included), write the window to PNG, exit.\n"
           "                     Exit status 0, or 2 with the error on stderr if the graph fails.\n"
           "                     Without a display it runs on Qt's offscreen platform.\n"
           "  --size WxH         the window's size in pixels (default 1600x1000, or the last one)\n"
           "  --scale F          the PNG is the window scaled down by F in (0, 1] (smooth)\n"
           "  --frame F          start at frame F\n"
           "  --view NODE        the viewer shows NODE (as V on it)\n"
           "  --select NODE      select NODE: the parameter panel shows it\n"
           "  --map-view latlong|hemispheres\n"
           "                     how an environment map output is drawn\n"
           "  --layer fg|bg|sum  which layers of a Layers output are shown\n"
           "  -h, --help         this text\n"
           "\n"
           "Qt's own options (-platform offscreen, -style …) are passed on to Qt.\n";
}

}  // namespace envy::nodes
