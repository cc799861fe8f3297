// libFuzzer target for one of our mesh readers (ENVY_FUZZ_FORMAT: 0 OFF, 1 PLY, 2 STL),
// fed the bytes of a file as readMesh() reads them. A reader may only return a mesh whose
// indices are in range, or throw envy::Error; anything else (a crash, a sanitizer report, a
// leak, another exception) is a finding (scripts/fuzz.sh, docs/reliability.md).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/scene/mesh_readers.h"
#include "core/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
#if ENVY_FUZZ_FORMAT == 0
        const envy::MeshData m = envy::readOff("fuzz.off", bytes);
#elif ENVY_FUZZ_FORMAT == 1
        const envy::MeshData m = envy::readPly("fuzz.ply", bytes);
#else
        const envy::MeshData m = envy::readStl("fuzz.stl", bytes);
#endif
        for (const auto& t : m.triangles)
            for (int k = 0; k < 3; ++k)
                if (t[k] >= m.positions.size()) std::abort();  // an index the renderer would overrun
        for (const auto& p : m.positions)
            for (int k = 0; k < 3; ++k)
                if (!envy::isFloatCoordinate(p[k])) std::abort();
    } catch (const envy::Error&) {
        // A located error is the right answer to a bad file.
    }
    return 0;
}
