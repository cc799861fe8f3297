#pragma once
/// \file The mesh readers behind readMesh() (scene_loader.h), one per format, and what they
/// share. Every reader checks each count against the bytes the file has before it allocates,
/// and throws envy::Error located at "FILE:LINE" (text) or "FILE: byte offset N" (binary) on
/// any bad input: none may crash, whatever the file holds (docs/reliability.md).
#include <cstddef>
#include <string>
#include <string_view>

#include "core/scene/scene_loader.h"

namespace envy {

/// OFF, COFF, NOFF, CNOFF (text): mesh_io.cpp.
MeshData readOff(const std::string& path, const std::string& text);
/// PLY 1.0, ASCII and binary little/big endian: mesh_ply.cpp.
MeshData readPly(const std::string& path, const std::string& bytes);
/// STL, ASCII and binary: mesh_stl.cpp. Corners shared by facets are merged.
MeshData readStl(const std::string& path, const std::string& bytes);

/// The whole of file \p path; throws envy::Error if it cannot be read.
std::string readMeshFile(const std::string& path);

/// \p s in quotes, cut to 40 characters, for "found 'x'" messages.
std::string quotedExcerpt(std::string_view s);

/// Whether \p v is a coordinate a mesh may have: finite as the float it is stored in.
bool isFloatCoordinate(double v);

}  // namespace envy
