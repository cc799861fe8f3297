// envylight-gui's command line (nodes/gui_args.h), parsed without Qt.
#include <gtest/gtest.h>

#include <vector>

#include "core/util/error.h"
#include "nodes/gui_args.h"

namespace envy::nodes {
namespace {

GuiArgs parse(std::vector<const char*> args) {
    args.insert(args.begin(), "envylight-gui");
    return parseGuiArgs(int(args.size()), args.data());
}

/// The message parse() throws ("" if it does not).
std::string errorOf(std::vector<const char*> args) {
    try {
        parse(std::move(args));
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(GuiArgs, NothingGivenOpensAnEmptyGraphInteractively) {
    const GuiArgs a = parse({});
    EXPECT_EQ(a.graph, "");
    EXPECT_FALSE(a.help);
    EXPECT_EQ(a.screenshot, "");
    EXPECT_EQ(a.width, 0);
    EXPECT_FALSE(a.frame);
}

TEST(GuiArgs, EveryScreenshotOptionIsRead) {
    const GuiArgs a = parse({"graphs/demo.envy", "--screenshot", "out.png", "--size", "800x600", "--frame", "-3", "--view", "env",
                             "--map-view", "hemispheres", "--layer", "fg", "--select", "sel"});
    EXPECT_EQ(a.graph, "graphs/demo.envy");
    EXPECT_EQ(a.screenshot, "out.png");
    EXPECT_EQ(a.width, 800);
    EXPECT_EQ(a.height, 600);
    EXPECT_EQ(a.scale, 1.0);
    EXPECT_EQ(parse({"--scale", "0.5"}).scale, 0.5);
    ASSERT_TRUE(a.frame);
    EXPECT_EQ(*a.frame, -3);
    EXPECT_EQ(a.viewNode, "env");
    EXPECT_EQ(a.selectNode, "sel");
    EXPECT_EQ(a.mapView, "hemispheres");
    EXPECT_EQ(a.layer, "fg");
    // The graph may come after the options too.
    EXPECT_EQ(parse({"--screenshot", "x.png", "g.envy"}).graph, "g.envy");
}

TEST(GuiArgs, HelpIsRecognisedAnywhere) {
    EXPECT_TRUE(parse({"--help"}).help);
    EXPECT_TRUE(parse({"g.envy", "-h"}).help);
    EXPECT_NE(guiUsage().find("--screenshot PNG"), std::string::npos);
    EXPECT_NE(guiUsage().find("--map-view latlong|hemispheres"), std::string::npos);
}

TEST(GuiArgs, QtsOwnOptionsAreSkippedWithTheirValue) {
    const GuiArgs a = parse({"-platform", "offscreen", "g.envy", "-reverse", "-style", "fusion"});
    EXPECT_EQ(a.graph, "g.envy");  // not "offscreen" nor "fusion"
}

TEST(GuiArgs, BadArgumentsSayWhichAndWhy) {
    EXPECT_EQ(errorOf({"--screenshot"}), "--screenshot: needs a value (see --help)");
    EXPECT_EQ(errorOf({"--size", "800"}),
              "--size: '800' is not WxH with W and H whole numbers of pixels in [64, 16384]");
    EXPECT_NE(errorOf({"--size", "800x"}), "");
    EXPECT_NE(errorOf({"--size", "10x10"}), "");     // too small to show anything
    EXPECT_NE(errorOf({"--size", "800x600x3"}), "");
    EXPECT_EQ(errorOf({"--scale", "2"}), "--scale: '2' is not a factor in (0, 1]");
    EXPECT_NE(errorOf({"--scale", "0"}), "");
    EXPECT_NE(errorOf({"--scale", "0.5x"}), "");
    EXPECT_EQ(errorOf({"--frame", "1.5"}), "--frame: '1.5' is not a whole frame number");
    EXPECT_EQ(errorOf({"--map-view", "cube"}), "--map-view: 'cube' is not one of latlong, hemispheres");
    EXPECT_EQ(errorOf({"--layer", "both"}), "--layer: 'both' is not one of fg, bg, sum");
    EXPECT_EQ(errorOf({"--screnshot", "x.png"}), "--screnshot: unknown option (see --help)");
    EXPECT_EQ(errorOf({"a.envy", "b.envy"}), "b.envy: a second graph file; envylight-gui opens one (already given: a.envy)");
    EXPECT_EQ(errorOf({"--view", ""}), "--view: needs a node id");
    EXPECT_EQ(errorOf({"--select"}), "--select: needs a value (see --help)");
}

}  // namespace
}  // namespace envy::nodes
