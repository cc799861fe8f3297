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

/// How a path parameter is written when a graph whose paths resolve against \p baseDir is
/// saved into folder \p fileDir: an absolute \p path stays exactly as it is (a graph saved
/// elsewhere still names /shots/maps/sky.exr), a relative one is rewritten relative to
/// \p fileDir so that it names the same file from there. Empty stays empty.
std::string pathForSave(const std::string& baseDir, const std::string& fileDir, const std::string& path);

/// A file chosen in a file dialog (\p chosen, absolute) as a graph stores it: relative to
/// \p baseDir when it lies inside that folder (the graph and its inputs move together),
/// else absolute. An empty \p baseDir keeps \p chosen absolute.
std::string pathForChosenFile(const std::string& baseDir, const std::string& chosen);

/// The folder of file \p path, absolute and normalised ("" stays the current folder's).
std::string folderOf(const std::string& path);

}  // namespace envy::nodes
