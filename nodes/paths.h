#pragma once
/// \file File names inside graphs: frame patterns and paths relative to the graph file.
#include <string>

namespace envy::nodes {

/// Whether \p pattern contains a frame pattern (a run of '#').
bool hasFramePattern(const std::string& pattern);

/// Replaces every run of '#' with the frame number, zero-padded to the run's length
/// (printf's %0Nd: "env.####.exr", 7 → "env.0007.exr"; −3 → "env.-003.exr"; a frame too
/// wide for the run is written whole).
std::string expandFramePattern(const std::string& pattern, int frame);

/// \p path resolved against folder \p baseDir (lexically normalised); absolute paths and
/// an empty \p baseDir leave it as it is. An empty \p path stays empty.
std::string resolvePath(const std::string& baseDir, const std::string& path);

/// \p path (absolute, or relative to the current folder) written relative to \p baseDir
/// when both lie under one root, else as an absolute path. Used when saving a graph.
std::string relativeTo(const std::string& baseDir, const std::string& path);

/// The folder of file \p path, absolute and normalised ("" stays the current folder's).
std::string folderOf(const std::string& path);

}  // namespace envy::nodes
