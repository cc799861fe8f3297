// The graph file's optional `viewer` block (nodes/viewer_state.h): what it accepts, the
// located errors it gives, and that it goes through a save and a load unchanged.
#include <gtest/gtest.h>

#include "nodes/graph_file.h"
#include "nodes/viewer_state.h"

namespace envy::nodes {
namespace {

using nlohmann::json;

std::string graphWithViewer(const std::string& viewer) {
    // The current graph version, so the errors are located (an upgraded file's are not).
    return "{\n  \"format\": \"envylight-graph\",\n  \"version\": " + std::to_string(kGraphVersion) +
           ",\n  \"nodes\": [],\n  \"viewer\": " + viewer + "\n}\n";
}

/// Every message of loading \p text, one per line ("" if it loads).
std::string loadErrors(const std::string& text) {
    try {
        parseGraph(text, "g.envy", "/tmp");
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST(ViewerState, TheBlockRoundTripsThroughSaveAndLoad) {
    ViewerState s;
    s.display = "Display P3";
    s.view = "ACES 1.0 SDR Video";
    s.look = "Darker (-1 stop)";
    s.exposure = -1.5;
    s.gamma = 2.2;
    s.channels = DisplayChannels::Luminance;
    GraphData g;
    g.viewer = s;
    const std::string text = graphToText(g, "/tmp");
    EXPECT_NE(text.find("\"viewer\": {"), std::string::npos);
    EXPECT_NE(text.find("\"channels\": \"luminance\""), std::string::npos);
    const GraphData back = parseGraph(text, "g.envy", "/tmp");
    ASSERT_TRUE(back.viewer);
    EXPECT_EQ(*back.viewer, s);
    EXPECT_EQ(graphToText(back, "/tmp"), text);  // byte-identical second save
}

TEST(ViewerState, FilesWithoutTheBlockLoadAndSaveWithoutIt) {
    const std::string text =
        "{\"format\": \"envylight-graph\", \"version\": " + std::to_string(kGraphVersion) + ", \"nodes\": []}";
    const GraphData g = parseGraph(text, "g.envy", "/tmp");
    EXPECT_FALSE(g.viewer);
    EXPECT_EQ(graphToText(g, "/tmp").find("viewer"), std::string::npos);
}

TEST(ViewerState, MissingKeysTakeTheirDefaults) {
    const GraphData g = parseGraph(graphWithViewer("{\"version\": 1, \"gamma\": 2}"), "g.envy", "/tmp");
    ASSERT_TRUE(g.viewer);
    ViewerState expected;
    expected.gamma = 2;
    EXPECT_EQ(*g.viewer, expected);
}

TEST(ViewerState, BadValuesAreReportedWithLineColumnAndPointer) {
    const std::string text = graphWithViewer(
        "{\"version\": 1, \"gama\": 2, \"exposure\": 40,\n    \"gamma\": 0, \"channels\": \"alpha\", \"look\": 3}");
    // Each located at its value: line 5 is `  "viewer": {"version": 1, "gama": 2, "exposure": 40,`.
    EXPECT_EQ(loadErrors(text),
              "g.envy:5:36: /viewer/gama: unknown key 'gama' of the viewer block (did you mean 'gamma'?)\n"
              "g.envy:6:46: /viewer/look: expected the look's name as a string, found the number 3\n"
              "g.envy:5:51: /viewer/exposure: exposure 40 is outside [-20.0, 20.0] stops\n"
              "g.envy:6:14: /viewer/gamma: gamma 0 is outside [0.1, 10.0]\n"
              "g.envy:6:29: /viewer/channels: expected one of \"rgb\", \"r\", \"g\", \"b\", \"luminance\", found the "
              "string \"alpha\"");
}

TEST(ViewerState, VersionsNewerThanThisProgramOrMissingAreRefused) {
    EXPECT_EQ(loadErrors(graphWithViewer("{\"version\": 2}")),
              "g.envy:5:25: /viewer/version: viewer block version 2 was written by a newer envyLight; this one reads "
              "versions up to 1 (please upgrade envyLight)");
    EXPECT_EQ(loadErrors(graphWithViewer("{\"display\": \"sRGB\"}")),
              "g.envy:5:13: /viewer: missing key 'version' (the viewer block's format version, 1)");
    EXPECT_EQ(loadErrors(graphWithViewer("[1]")), "g.envy:5:13: /viewer: expected the viewer's settings as an object, found an array of 1");
}

TEST(ViewerState, ConvertsToAndFromDisplaySettings) {
    ViewerState s;
    s.view = "Log";
    s.exposure = 2;
    s.gamma = 0.5;
    s.channels = DisplayChannels::Green;
    const DisplaySettings d = displaySettingsOf(s, "cfg.ocio");
    EXPECT_EQ(d.config, "cfg.ocio");
    EXPECT_EQ(d.view, "Log");
    EXPECT_FLOAT_EQ(d.exposure, 2.0f);
    EXPECT_FLOAT_EQ(d.gamma, 0.5f);
    EXPECT_EQ(d.channels, DisplayChannels::Green);
    EXPECT_EQ(viewerStateOf(d), s);
    EXPECT_TRUE(validateViewerJson(viewerStateToJson(s)).empty());
}

}  // namespace
}  // namespace envy::nodes
