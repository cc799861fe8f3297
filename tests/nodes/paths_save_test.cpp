// How path parameters are written on Save As and stored from a file dialog (nodes/paths.h),
// checked against the files they must name.
#include <gtest/gtest.h>

#include <filesystem>

#include <fstream>
#include <unistd.h>

#include "nodes/graph_file.h"
#include "nodes/paths.h"

namespace envy::nodes {
namespace {

namespace fs = std::filesystem;

TEST(PathForSave, AnAbsolutePathStaysAbsoluteWhereverTheGraphIsSaved) {
    EXPECT_EQ(pathForSave("/work/graphs", "/work/elsewhere/deep", "/shots/maps/sky.exr"), "/shots/maps/sky.exr");
    EXPECT_EQ(pathForSave("/work/graphs", "/work/graphs", "/shots/maps/sky.####.exr"), "/shots/maps/sky.####.exr");
}

TEST(PathForSave, ARelativePathIsReExpressedToNameTheSameFile) {
    const std::string base = "/work/graphs", to = "/work/graphs/sub/deeper";
    const std::string written = pathForSave(base, to, "../maps/sky.exr");
    EXPECT_EQ(written, "../../../maps/sky.exr");
    // Resolved from where it was saved, it is the file it was before.
    EXPECT_EQ(resolvePath(to, written), resolvePath(base, "../maps/sky.exr"));
    EXPECT_EQ(resolvePath(to, written), "/work/maps/sky.exr");
    // Saved into the same folder, it is written as it was.
    EXPECT_EQ(pathForSave(base, base, "maps/sky.exr"), "maps/sky.exr");
    EXPECT_EQ(pathForSave(base, to, ""), "");
}

TEST(PathForChosenFile, InsideTheGraphsFolderRelativeElseAbsolute) {
    EXPECT_EQ(pathForChosenFile("/work/graphs", "/work/graphs/maps/sky.exr"), "maps/sky.exr");
    EXPECT_EQ(pathForChosenFile("/work/graphs/", "/work/graphs/sky.exr"), "sky.exr");
    EXPECT_EQ(pathForChosenFile("/work/graphs", "/work/data/sky.exr"), "/work/data/sky.exr");
    EXPECT_EQ(pathForChosenFile("/work/graphs", "/work/graphs-old/sky.exr"), "/work/graphs-old/sky.exr");
    EXPECT_EQ(pathForChosenFile("", "/work/data/sky.exr"), "/work/data/sky.exr");
    // What is stored resolves to the chosen file.
    EXPECT_EQ(resolvePath("/work/graphs", pathForChosenFile("/work/graphs", "/work/graphs/a/../maps/sky.exr")),
              "/work/graphs/maps/sky.exr");
}

TEST(PathForSave, SaveGraphIntoAnotherFolderKeepsAbsolutePathsAndMovesRelativeOnes) {
    const fs::path dir = fs::temp_directory_path() / ("envy-paths-" + std::to_string(::getpid()));
    fs::create_directories(dir / "shot" / "sub");
    const std::string text = R"({"format": "envylight-graph", "version": 1, "nodes": [
        {"id": "abs", "type": "envy.EnvMap", "params": {"file": "/shots/maps/sky.exr"}},
        {"id": "rel", "type": "envy.EnvMap", "params": {"file": "maps/sun.exr"}}]})";
    const GraphData g = parseGraph(text, "g.envy", (dir / "shot").string());
    saveGraph(g, (dir / "shot" / "sub" / "moved.envy").string());
    const GraphData back = loadGraph((dir / "shot" / "sub" / "moved.envy").string());
    auto file = [](const GraphData& d, const std::string& id) {
        return std::get<std::string>(d.findNode(id)->param("file").constant());
    };
    EXPECT_EQ(file(back, "abs"), "/shots/maps/sky.exr");
    EXPECT_EQ(file(back, "rel"), "../maps/sun.exr");
    EXPECT_EQ(resolvePath(back.baseDir, file(back, "rel")), (dir / "shot" / "maps" / "sun.exr").string());
    fs::remove_all(dir);
}

}  // namespace
}  // namespace envy::nodes
