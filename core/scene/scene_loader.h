#pragma once
/// \file Scene files (docs/scene-format.md) and mesh readers.
#include <memory>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_description.h"

namespace envy {

/// The newest scene-format version this program reads (older ones are upgraded on load).
constexpr int kSceneFormatVersion = 2;
/// The frame loadScene(path) evaluates: the first frame of a graph's default range.
constexpr int kDefaultSceneFrame = 1;

/// Reads an `envylight-scene` JSON file of any version up to kSceneFormatVersion: parses it,
/// upgrades it, checks every key and reads its meshes, once; the result makes the scene at any
/// frame (SceneDescription::at) without reading a file again. Throws envy::Error naming the
/// file and the JSON path (and line/column for syntax errors) of what is wrong: unknown keys,
/// wrong types, missing meshes, unsorted keyframes, unsupported versions.
std::shared_ptr<const SceneDescription> loadSceneDescription(const std::string& path);

/// How many times loadSceneDescription() has been called in this process, failed calls
/// included (for tests and statistics: a read is the costly part of loading a scene).
size_t sceneDescriptionReads();

/// The scene of file \p path at \p frame (values hold before the first keyframe and after the
/// last). Throws as loadSceneDescription() does. Rendering several frames of one file is
/// cheaper through loadSceneDescription().
Scene loadScene(const std::string& path, int frame);

/// The scene at kDefaultSceneFrame: for files without keyframes, the scene; for callers that
/// do not deal in frames.
Scene loadScene(const std::string& path);

/// Triangle mesh as read from disk (object space).
struct MeshData {
    std::vector<Vec3> positions;
    std::vector<glm::uvec3> triangles;
};

/// Reads OFF, PLY (ASCII and binary), STL (ASCII and binary; shared corners merged) with our
/// own readers and OBJ with VTK's, by extension; polygons are fan-triangulated. Throws
/// envy::Error with the file and the line ("FILE:N") or byte ("FILE: byte offset N") on bad
/// input; no input crashes it or allocates more than the file can hold.
MeshData readMesh(const std::string& path);

}  // namespace envy
