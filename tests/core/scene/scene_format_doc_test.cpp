// docs/scene-format.md against the loader: every example scene in it loads, the animated
// one is animated over the frames the text says, and the format version it states is the
// program's.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "core/scene/scene_loader.h"
#include "test_util.h"

namespace envy {
namespace {

std::string readDoc() {
    std::ifstream in(std::string(ENVY_SOURCE_DIR) + "/docs/scene-format.md", std::ios::binary);
    EXPECT_TRUE(in);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(SceneFormatDoc, TheExamplesLoad) {
    const std::string doc = readDoc();
    const std::regex block("```json\n([\\s\\S]*?)```");
    const bool samples = !test::sampleMesh("bunny00.off").empty();
    test::TempDir dir;
    int loaded = 0, animated = 0, blocks = 0;
    for (auto it = std::sregex_iterator(doc.begin(), doc.end(), block); it != std::sregex_iterator(); ++it) {
        std::string text = (*it)[1];
        ++blocks;
        SCOPED_TRACE(text.substr(0, 200));
        // The examples name the sample meshes as the shipped scenes do, from graphs/scenes/.
        const std::string from = "../../data/samples";
        if (text.find(from) != std::string::npos) {
            if (!samples) continue;
            for (size_t p; (p = text.find(from)) != std::string::npos;)
                text.replace(p, from.size(), ENVY_SAMPLES_DIR);
        }
        const auto d =
            loadSceneDescription(dir.write("example" + std::to_string(blocks) + ".scene.json", text));
        EXPECT_EQ(d->fileVersion(), kSceneFormatVersion) << "the examples show the current version";
        ++loaded;
        if (d->animated()) {
            ++animated;
            EXPECT_EQ(d->keyRange(), (KeyRange{1, 24}));
            EXPECT_NE(d->at(1).contentHash(), d->at(24).contentHash());
        }
    }
    EXPECT_EQ(blocks, 2);
    EXPECT_GE(loaded, 1);
    EXPECT_EQ(animated, 1);
}

TEST(SceneFormatDoc, StatesTheVersionThisProgramReads) {
    const std::string doc = readDoc();
    EXPECT_NE(doc.find("which reads up to version " + std::to_string(kSceneFormatVersion) + ";"),
              std::string::npos);
    EXPECT_NE(doc.find("- **" + std::to_string(kSceneFormatVersion) + "** — "), std::string::npos);
}

}  // namespace
}  // namespace envy
