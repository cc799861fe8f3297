#pragma once
/// \file Scene files (docs/scene-format.md) and mesh readers.
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace envy {

/// Loads an `envylight-scene` JSON file. Throws envy::Error naming the file and the JSON
/// path (and line/column for syntax errors) of what is wrong: unknown keys, wrong types,
/// missing meshes, unsupported versions.
Scene loadScene(const std::string& path);

/// Triangle mesh as read from disk (object space).
struct MeshData {
    std::vector<Vec3> positions;
    std::vector<glm::uvec3> triangles;
};

/// Reads OFF (own reader, polygons fan-triangulated), PLY, OBJ, STL (VTK readers), by
/// extension. Throws envy::Error with the file (and line for OFF) on bad input.
MeshData readMesh(const std::string& path);

}  // namespace envy
