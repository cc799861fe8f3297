// The CLI's top-level behaviour and its answer to bad input: every user error prints
// "envylight: error: WHERE: WHAT" naming the file (and where in it) and exits with status 2,
// never a crash (docs/cli.md). Each test runs the real binary on files made here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "core/envmap/envmap_io.h"
#include "core/image/exr_io.h"
#include "tests/app/cli_test_util.h"

namespace envy::test {
namespace {

// ---- top level -------------------------------------------------------------------------

TEST(CliTopLevel, NoArgumentsPrintsUsageToStderrAndExits2) {
    CliSandbox box;
    const CliRun r = box.run({});
    ASSERT_TRUE(r.exited) << r.describe();
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("usage: envylight <command>"), std::string::npos) << r.describe();
    for (const char* verb : {"precompute", "render", "convert", "info"})
        EXPECT_NE(r.err.find(verb), std::string::npos) << verb << " missing from the usage";
    EXPECT_TRUE(r.out.empty()) << r.describe();
}

TEST(CliTopLevel, HelpPrintsUsageToStdoutAndExits0) {
    CliSandbox box;
    for (const char* flag : {"--help", "-h", "help"}) {
        const CliRun r = box.run({flag});
        ASSERT_TRUE(r.exited) << flag << "\n" << r.describe();
        EXPECT_EQ(r.status, 0) << flag;
        EXPECT_NE(r.out.find("usage: envylight <command>"), std::string::npos) << flag << "\n"
                                                                               << r.describe();
    }
}

TEST(CliTopLevel, EachVerbHasHelpThatExits0) {
    CliSandbox box;
    for (const char* verb : {"precompute", "render", "convert", "info"}) {
        const CliRun r = box.run({verb, "--help"});
        ASSERT_TRUE(r.exited) << verb << "\n" << r.describe();
        EXPECT_EQ(r.status, 0) << verb << "\n" << r.describe();
        EXPECT_NE(r.out.find(std::string("usage: envylight ") + verb), std::string::npos) << r.describe();
    }
}

TEST(CliTopLevel, UnknownVerbIsAnError) {
    CliSandbox box;
    const CliRun r = box.run({"frobnicate", "x"});
    expectUserError(r, {"unknown command 'frobnicate'", "envylight --help"});
}

// ---- options -------------------------------------------------------------------------

TEST(CliErrors, UnknownOptionNamesTheOptionAndTheVerb) {
    CliSandbox box;
    writeText(box.file("s.scene.json"), sceneJson(sphereOnPlaneObjects()));
    expectUserError(box.run({"precompute", box.file("s.scene.json"), "--bogus"}),
                    {"precompute: unknown option '--bogus'"});
    expectUserError(box.run({"convert", "a.exr", "b.exr", "--face-size", "8"}),
                    {"convert: unknown option '--face-size'"});
    // An option that needs values, given too few.
    expectUserError(box.run({"convert", "a.exr", "b.exr", "--rotate-deg", "0", "90"}),
                    {"convert", "--rotate-deg needs 3 values"});
    EXPECT_TRUE(box.cacheFiles().empty());
}

TEST(CliErrors, WrongNumberOfArguments) {
    CliSandbox box;
    expectUserError(box.run({"info"}), {"info: expected 1 argument (FILE), got 0"});
    expectUserError(box.run({"convert", "only-one.exr"}), {"convert: expected 2 arguments (IN OUT), got 1"});
}

TEST(CliErrors, RenderWithoutEnvOrWithABadBackgroundIsAnError) {
    CliSandbox box;
    writeText(box.file("s.scene.json"), sceneJson(sphereOnPlaneObjects()));
    expectUserError(box.run({"render", box.file("s.scene.json"), "--out", box.file("out")}),
                    {"render: --env MAP is required"});
    writeExr(box.file("env.exr"), latLongImage(8, [](const Vec3&) { return Rgb(1); }), EnvmapLayout::LatLong);
    expectUserError(box.run({"render", box.file("s.scene.json"), "--env", box.file("env.exr"), "--out",
                             box.file("out"), "--background", "blurry"}),
                    {"render: --background must be 'sharp' or 'light', got 'blurry'"});
    EXPECT_FALSE(std::filesystem::exists(box.file("out")));
    EXPECT_TRUE(box.cacheFiles().empty()) << "nothing should be computed before the options are checked";
}

TEST(CliErrors, BadViewListsTheValidViewsAndFailsBeforeAnyWork) {
    CliSandbox box;
    writeText(box.file("s.scene.json"), sceneJson(sphereOnPlaneObjects()));
    writeExr(box.file("env.exr"), latLongImage(8, [](const Vec3&) { return Rgb(1); }), EnvmapLayout::LatLong);
    const std::string config = std::string(ENVY_SOURCE_DIR) + "/config/ocio/config.ocio";
    const CliRun r = box.run({"render", box.file("s.scene.json"), "--env", box.file("env.exr"), "--out",
                              box.file("out"), "--ocio-config", config, "--view", "Filmic-ish"});
    // The project's config: display sRGB has views Standard, ACES 1.0 SDR Video, Log, Raw.
    expectUserError(r, {config, "unknown view \"Filmic-ish\"", "\"sRGB\"", "Standard", "Raw"});
    EXPECT_FALSE(std::filesystem::exists(box.file("out")));
    EXPECT_TRUE(box.cacheFiles().empty());
}

// ---- scene files -------------------------------------------------------------------------

TEST(CliErrors, MissingSceneFile) {
    CliSandbox box;
    const std::string path = box.file("nowhere.scene.json");
    expectUserError(box.run({"precompute", path}), {path + ": cannot open scene file"});
    // info checks existence itself, before looking at the extension.
    expectUserError(box.run({"info", path}), {path + ": no such file"});
}

TEST(CliErrors, MalformedSceneJsonGivesLineAndColumn) {
    CliSandbox box;
    const std::string path = box.file("broken.scene.json");
    // Line 3, column 13 is the '1' where a ':' is expected (the example of docs/scene-format.md).
    writeText(path, "{\n  \"format\": \"envylight-scene\",\n  \"version\" 1,\n  \"objects\": []\n}\n");
    for (const char* verb : {"precompute", "info"}) {
        const CliRun r = box.run({verb, path});
        expectUserError(r, {path + ":3:13: ", "syntax error", "expected ':'"});
    }
}

TEST(CliErrors, UnknownSceneKeyGivesItsJsonPath) {
    CliSandbox box;
    const std::string path = box.file("typo.scene.json");
    writeText(path, sceneJson(R"(    { "primitive": "sphere", "materal": { "kd": 0.5 } })"));
    const CliRun r = box.run({"precompute", path});
    expectUserError(r, {path + ": /objects/0/materal: unknown key", "did you mean 'material'?"});
    EXPECT_TRUE(box.cacheFiles().empty());
}

// ---- environment maps -------------------------------------------------------------------

/// A small valid lat-long EXR, uncompressed float so its bytes can be edited predictably.
void writeRawLatLong(const std::string& path, const ImageRgb& img) {
    writeExr(path, img, EnvmapLayout::LatLong, ExrPixelType::Float, ExrCompression::None);
}

TEST(CliErrors, MissingEnvMap) {
    CliSandbox box;
    writeText(box.file("s.scene.json"), sceneJson(sphereOnPlaneObjects()));
    const std::string env = box.file("no-such-map.exr");
    expectUserError(box.run({"render", box.file("s.scene.json"), "--env", env, "--out", box.file("out")}),
                    {env + ": cannot open", "No such file"});
    expectUserError(box.run({"convert", env, box.file("o.exr")}), {env + ": cannot open"});
    EXPECT_FALSE(std::filesystem::exists(box.file("o.exr")));
}

TEST(CliErrors, TruncatedExr) {
    CliSandbox box;
    const std::string path = box.file("cut.exr");
    writeRawLatLong(path, latLongImage(16, [](const Vec3& d) { return Rgb(1 + d.y); }));
    std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
    expectUserError(box.run({"convert", path, box.file("o.exr")}),
                    {path + ": truncated or corrupt EXR file"});
    expectUserError(box.run({"info", path}), {path + ": truncated or corrupt EXR file"});
    writeText(box.file("s.scene.json"), sceneJson(sphereOnPlaneObjects()));
    expectUserError(box.run({"render", box.file("s.scene.json"), "--env", path, "--out", box.file("out")}),
                    {path + ": truncated or corrupt EXR file"});
    EXPECT_FALSE(std::filesystem::exists(box.file("o.exr")));
}

TEST(CliErrors, ExrWithNanPixels) {
    CliSandbox box;
    const std::string path = box.file("nan.exr");
    // writeExr() refuses NaN, so write a sentinel at pixel (5, 3) and patch its bytes in the
    // uncompressed file (channels are stored as raw floats there) to a quiet NaN.
    ImageRgb img = latLongImage(8, [](const Vec3&) { return Rgb(0.25f); });
    const float sentinel = 1234.5678f;
    img.at(5, 3) = Rgb(0.25f, sentinel, 0.25f);
    writeRawLatLong(path, img);
    std::string bytes = readText(path);
    char pattern[4];
    std::memcpy(pattern, &sentinel, 4);
    const size_t at = bytes.find(std::string(pattern, 4));
    ASSERT_NE(at, std::string::npos);
    ASSERT_EQ(bytes.find(std::string(pattern, 4), at + 1), std::string::npos) << "sentinel must be unique";
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&bytes[at], &nan, 4);
    writeText(path, bytes);

    expectUserError(box.run({"convert", path, box.file("o.exr")}),
                    {path + ": pixel (5, 3) is NaN (1 pixel is NaN or infinite)"});
    expectUserError(box.run({"info", path}), {path + ": pixel (5, 3) is NaN"});
}

TEST(CliErrors, NonTwoToOneImageWithoutEnvmapAttribute) {
    CliSandbox box;
    const std::string path = box.file("wide.exr");
    writeExr(path, ImageRgb(48, 16, Rgb(1)), EnvmapLayout::None);
    const std::vector<std::string> phrases = {path + ": image is 48×16 and has no envmap attribute",
                                              "neither 2:1 (lat-long) nor 1:6 (cube)"};
    expectUserError(box.run({"convert", path, box.file("o.exr")}), phrases);
    writeText(box.file("s.scene.json"), sceneJson(sphereOnPlaneObjects()));
    expectUserError(box.run({"render", box.file("s.scene.json"), "--env", path, "--out", box.file("out")}),
                    phrases);
}

TEST(CliErrors, GarbageBytesNamedExrOrEnvt) {
    CliSandbox box;
    std::string garbage(4096, '\0');
    for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = char((i * 2654435761u) >> 13);
    const std::string exr = box.file("garbage.exr"), envt = box.file("garbage.envt");
    writeText(exr, garbage);
    writeText(envt, garbage);
    expectUserError(box.run({"info", exr}), {exr + ": not an OpenEXR file"});
    expectUserError(box.run({"convert", exr, box.file("o.exr")}), {exr + ": not an OpenEXR file"});
    const CliRun r = box.run({"info", envt});
    expectUserError(r, {envt + ": "});
    EXPECT_EQ(r.out.find("every checksum verified"), std::string::npos) << r.describe();
}

TEST(CliErrors, InfoOnATextFile) {
    CliSandbox box;
    const std::string path = box.file("notes.txt");
    writeText(path, "not an image\n");
    expectUserError(box.run({"info", path}), {path + ": don't know what this is", ".exr", ".json", ".envt"});
}

// ---- outputs -----------------------------------------------------------------------------

TEST(CliErrors, UnwritableOutDirectory) {
    CliSandbox box;
    writeText(box.file("s.scene.json"), sceneJson(sphereOnPlaneObjects()));
    writeExr(box.file("env.exr"), latLongImage(8, [](const Vec3&) { return Rgb(1); }), EnvmapLayout::LatLong);
    // A folder below a regular file can be created by nobody, root included.
    writeText(box.file("plain-file"), "x");
    const std::string out = box.file("plain-file") + "/renders";
    const CliRun r =
        box.run({"render", box.file("s.scene.json"), "--env", box.file("env.exr"), "--out", out});
    expectUserError(r, {out, "cannot create"});

    // convert into a folder that does not exist (writeEnvMap does not create parents).
    const std::string target = box.file("missing-dir") + "/o.exr";
    expectUserError(box.run({"convert", box.file("env.exr"), target}), {target});

    if (::geteuid() != 0) {  // permission bits bind only non-root users
        std::filesystem::create_directories(box.file("ro"));
        std::filesystem::permissions(box.file("ro"),
                                     std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
        expectUserError(box.run({"render", box.file("s.scene.json"), "--env", box.file("env.exr"), "--out",
                                 box.file("ro")}),
                        {box.file("ro")});
        std::filesystem::permissions(box.file("ro"), std::filesystem::perms::owner_all);
    }
}

TEST(CliErrors, OutOfRangeAndNonFiniteOptionValues) {
    CliSandbox box;
    writeExr(box.file("env.exr"), latLongImage(8, [](const Vec3&) { return Rgb(1); }), EnvmapLayout::LatLong);
    const std::string in = box.file("env.exr"), out = box.file("o.exr");
    expectUserError(box.run({"convert", in, out, "--height", "-5"}), {"--height must be between 1 and 16384"});
    expectUserError(box.run({"convert", in, out, "--face-res", "99999"}), {"--face-res must be between 1 and 8192"});
    expectUserError(box.run({"convert", in, out, "--face-res", "99999999999"}), {"--face-res expects an integer"});
    expectUserError(box.run({"convert", in, out, "--rotate-deg", "nan", "0", "0"}), {"expects finite numbers", "nan"});
    expectUserError(box.run({"convert", in, box.file("o.hdr")}), {"o.hdr", "name the output .exr"});
    EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliErrors, GarbageCacheIsNotAnnouncedAsACache) {
    CliSandbox box;
    writeText(box.file("junk.envt"), "not a cache at all");
    const CliRun r = box.run({"info", box.file("junk.envt")});
    expectUserError(r, {"junk.envt"});
    EXPECT_EQ(r.out.find("envylight transport cache"), std::string::npos) << r.describe();
}

}  // namespace
}  // namespace envy::test
