#pragma once
/// \file Helpers shared by the scene tests: scratch files and sample-data paths.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace envy::test {

/// A scratch folder removed at the end of the test.
class TempDir {
public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name =
            std::string("envy-scene-") + (info ? info->name() : "x") + "-" + std::to_string(::getpid());
        path_ = std::filesystem::temp_directory_path() / name;
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    /// Writes \p text to \p name inside the folder; returns its path.
    std::string write(const std::string& name, const std::string& text) const {
        const auto p = path_ / name;
        std::filesystem::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

/// The message of the envy::Error that \p load throws, with \p dir's path replaced by "D"
/// (so expectations read as a user sees them, less the scratch folder); "no error" if none.
template <class F>
std::string errorOf(const TempDir& dir, F&& load) {
    try {
        load();
    } catch (const std::exception& e) {
        std::string m = e.what();
        const std::string d = dir.path().string();
        for (size_t p; (p = m.find(d)) != std::string::npos;) m.replace(p, d.size(), "D");
        return m;
    }
    return "no error";
}

/// \p message with the line and column of a located JSON value dropped ("S:4:97: /a/b: …" →
/// "S: /a/b: …"), for expectations about the pointer and text alone; syntax errors'
/// "S:1:5: malformed …" keep theirs. SceneLoader.SemanticErrorsSayLineAndColumn checks them.
inline std::string withoutLineColumn(const std::string& message) {
    static const std::regex located(R"(:[0-9]+:[0-9]+: /)");
    return std::regex_replace(message, located, ": /");
}

/// Path of a sample mesh, or "" when the sample data is not installed.
inline std::string sampleMesh(const std::string& name) {
    const std::string p = std::string(ENVY_SAMPLES_DIR) + "/meshes/" + name;
    return std::filesystem::exists(p) ? p : std::string();
}

}  // namespace envy::test
