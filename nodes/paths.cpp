#include "nodes/paths.h"

#include <cstdio>
#include <filesystem>

namespace envy::nodes {

namespace fs = std::filesystem;

bool hasFramePattern(const std::string& pattern) { return pattern.find('#') != std::string::npos; }

std::string expandFramePattern(const std::string& pattern, int frame) {
    std::string out;
    for (size_t i = 0; i < pattern.size();) {
        if (pattern[i] != '#') {
            out += pattern[i++];
            continue;
        }
        size_t j = i;
        while (j < pattern.size() && pattern[j] == '#') ++j;
        char buf[32];
        std::snprintf(buf, sizeof buf, "%0*d", int(j - i), frame);
        out += buf;
        i = j;
    }
    return out;
}

std::string resolvePath(const std::string& baseDir, const std::string& path) {
    if (path.empty()) return path;
    const fs::path p(path);
    if (p.is_absolute() || baseDir.empty()) return p.lexically_normal().string();
    return (fs::path(baseDir) / p).lexically_normal().string();
}

std::string relativeTo(const std::string& baseDir, const std::string& path) {
    if (path.empty()) return path;
    const fs::path abs = fs::absolute(fs::path(path)).lexically_normal();
    const fs::path base = fs::absolute(fs::path(baseDir.empty() ? "." : baseDir)).lexically_normal();
    if (abs.root_path() != base.root_path()) return abs.string();
    const fs::path rel = abs.lexically_relative(base);
    return rel.empty() ? abs.string() : rel.generic_string();
}

std::string pathForSave(const std::string& baseDir, const std::string& fileDir, const std::string& path) {
    if (path.empty() || fs::path(path).is_absolute()) return path;
    return relativeTo(fileDir, resolvePath(baseDir, path));
}

std::string pathForChosenFile(const std::string& baseDir, const std::string& chosen) {
    const fs::path abs = fs::absolute(fs::path(chosen)).lexically_normal();
    if (baseDir.empty()) return abs.string();
    const fs::path rel = abs.lexically_relative(fs::absolute(fs::path(baseDir)).lexically_normal());
    // Inside the folder: no step up. Outside (or on another root): absolute.
    if (rel.empty() || *rel.begin() == "..") return abs.string();
    return rel.generic_string();
}

std::string folderOf(const std::string& path) {
    return fs::absolute(fs::path(path)).lexically_normal().parent_path().string();
}

}  // namespace envy::nodes
