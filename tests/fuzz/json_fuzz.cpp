// libFuzzer target for our JSON readers (ENVY_FUZZ_FORMAT: 0 scene files, 1 stroke files):
// the loader must return or throw envy::Error; nlohmann's own exceptions escaping, a crash or
// a sanitizer report are findings. Scene meshes are read relative to a scratch folder with
// one valid mesh (m.off) in it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/edit/strokes.h"
#include "core/scene/scene_loader.h"
#include "core/util/error.h"

namespace {

const std::string& scratch() {
    static const std::string dir = [] {
        const auto d = std::filesystem::temp_directory_path() / ("envy-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::ofstream(d / "m.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
        return d.string();
    }();
    return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
#if ENVY_FUZZ_FORMAT == 0
        const std::string path = scratch() + "/s.scene.json";
        std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
        const auto d = envy::loadSceneDescription(path);
        // Evaluate it where its animation starts and ends, as a render would.
        (void)d->at(1);
        if (auto r = d->keyRange()) {
            (void)d->at(r->first);
            (void)d->at(r->last);
        }
#else
        (void)envy::parseStrokes(text, "fuzz.json");
#endif
    } catch (const envy::Error&) {
    }
    return 0;
}
