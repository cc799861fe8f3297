// core/edit/layers_io.h: layer sets written for an external editor and read back (§6's
// integrated workflow), on a toy scene's real selection at tiny resolutions.
#include "core/edit/layers_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/edit/edits.h"
#include "core/edit/selection.h"
#include "core/envmap/convert.h"
#include "core/envmap/envmap_io.h"
#include "core/image/exr_io.h"
#include "core/util/error.h"
#include "core/util/hash.h"
#include "tests/core/edit/toy_scene.h"
#include "tests/core/image/temp_dir.h"

namespace envy {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kLight = test::SphereHighlight::kLight, kEdit = test::SphereHighlight::kEdit;

/// The toy sphere's highlight selection (in luminance, from "strokes.json"), and a scratch
/// folder.
struct Fixture : test::SphereHighlight {
    test::TempDir dir;
    std::string base;
    Fixture() : SphereHighlight(ChannelMode::Luminance, "strokes.json") { base = dir.file("set"); }
    std::string sidecar() const { return base + ".layers.json"; }
    std::vector<std::string> write(EnvmapLayout layout, bool withMask = true, int height = 0) {
        LayersWriteOptions o;
        o.layout = layout;
        o.latLongHeight = height;
        return writeLayers(base, sel.layers, withMask ? &sel.mask : nullptr, o);
    }
};

bool sameBits(const CubeMap& a, const CubeMap& b) {
    return a.faceRes() == b.faceRes() &&
           std::memcmp(a.texels().data(), b.texels().data(), a.texelCount() * sizeof(Rgb)) == 0;
}

bool sameBits(const std::vector<Rgb>& a, const std::vector<Rgb>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Rgb)) == 0;
}

void expectSameTransport(const StrokeTransport& a, const StrokeTransport& b) {
    EXPECT_EQ(a.pixels, b.pixels);
    EXPECT_EQ(a.lightFaceRes, b.lightFaceRes);
    EXPECT_TRUE(sameBits(a.rows, b.rows));
    EXPECT_TRUE(sameBits(a.density, b.density));
}

/// Every field of the context, bit for bit (floats compared as floats: ±0 do not occur).
void expectSameContext(const SelectionContext& a, const SelectionContext& b) {
    EXPECT_EQ(strokesToJson(a.strokes), strokesToJson(b.strokes));
    EXPECT_EQ(hashStrokes(a.strokes), hashStrokes(b.strokes));
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.channels, b.channels);
    EXPECT_EQ(a.epsilon, b.epsilon);
    EXPECT_EQ(a.meanIntensity, b.meanIntensity);
    EXPECT_EQ(a.meanAlbedo, b.meanAlbedo);
    EXPECT_EQ(a.epsScale, b.epsScale);
    EXPECT_EQ(a.renderedIn, b.renderedIn);
    EXPECT_EQ(a.renderedOut, b.renderedOut);
    EXPECT_EQ(a.transportKey, b.transportKey);
    expectSameTransport(a.in, b.in);
    expectSameTransport(a.out, b.out);
}

json readJson(const std::string& path) {
    std::ifstream in(path);
    return json::parse(in);
}

void writeJson(const std::string& path, const json& j) { std::ofstream(path) << j.dump(2); }

/// The message readLayers() throws.
std::string readError(const std::string& sidecar) {
    try {
        readLayers(sidecar);
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

Rgb relativeDifference(const Rgb& a, const Rgb& b) {
    return glm::abs(a - b) / glm::max(glm::abs(b), Rgb(1e-20f));
}

TEST(LayersIo, CubeLayoutRoundTripIsBitIdentical) {
    Fixture f;
    const std::vector<std::string> written = f.write(EnvmapLayout::Cube);
    const LayersFiles names = layersFiles(f.base);
    EXPECT_EQ(written, (std::vector<std::string>{names.foreground, names.background, names.mask,
                                                 names.transportIn, names.transportOut, names.sidecar}));
    // Only those files: no temporaries left behind.
    EXPECT_EQ(f.dir.list().size(), 6u);

    const LayersFromFiles r = readLayers(f.sidecar());
    EXPECT_TRUE(r.warnings.empty());
    EXPECT_EQ(r.files.size(), 6u);
    EXPECT_EQ(r.files.front(), f.sidecar());
    EXPECT_TRUE(sameBits(r.layers.foreground, f.sel.layers.foreground));
    EXPECT_TRUE(sameBits(r.layers.background, f.sel.layers.background));
    EXPECT_TRUE(sameBits(r.mask, f.sel.mask));
    ASSERT_TRUE(r.layers.context);
    expectSameContext(*r.layers.context, *f.sel.layers.context);
    EXPECT_EQ(r.layers.context->strokes.source, f.sidecar() + ": /context/strokes");
    // L = Lf + Lb still holds exactly.
    for (size_t k = 0; k < f.env.texelCount(); ++k) ASSERT_EQ(r.layers.sum()[k], f.env[k]) << k;
}

TEST(LayersIo, TheEditorFilesAreOrdinaryEnvironmentMaps) {
    Fixture f;
    f.write(EnvmapLayout::LatLong, true, 24);
    const LayersFiles names = layersFiles(f.base);
    for (const std::string& file : {names.foreground, names.background, names.mask}) {
        const ExrInfo info = probeExr(file);
        EXPECT_EQ(info.layout, EnvmapLayout::LatLong) << file;
        EXPECT_EQ(info.width, 48);
        EXPECT_EQ(info.height, 24);
        ASSERT_EQ(info.channels.size(), 3u);
        EXPECT_EQ(info.channels[0].type, "float");  // 32-bit: nothing lost to half
    }
    EXPECT_EQ(probeExr(names.transportIn).layout, EnvmapLayout::Cube);  // the context is always a cube
    const json side = readJson(names.sidecar);
    EXPECT_EQ(side["format"], "envylight-layers");
    EXPECT_EQ(side["version"], 2);
    EXPECT_EQ(side["generation"].get<std::string>().size(), 16u);
    for (const std::string& file : {names.foreground, names.background, names.mask, names.transportIn})
        EXPECT_EQ(probeExr(file).strings.at(kLayersGenerationAttribute), side["generation"]) << file;
    EXPECT_EQ(side["face_res"], kEdit);
    EXPECT_EQ(side["foreground"],
              (json{{"file", "set.fg.exr"}, {"layout", "latlong"}, {"width", 48}, {"height", 24}}));
    EXPECT_EQ(side["context"]["kind"], "highlight");
    EXPECT_EQ(side["context"]["channels"], "luminance");
    EXPECT_EQ(side["context"]["t_in"]["light_face_res"], kLight);
    EXPECT_EQ(side["context"]["transport_key"], hex64(f.sel.layers.context->transportKey));
}

TEST(LayersIo, LatLongRoundTripKeepsEnergyAndTheContextExactly) {
    Fixture f;
    f.write(EnvmapLayout::LatLong, true, 4 * kEdit);  // a lat-long finer than the cube, as editors like
    const LayersFromFiles r = readLayers(f.sidecar());
    EXPECT_TRUE(r.warnings.empty());  // resampling a lat-long set is expected, not news
    ASSERT_EQ(r.layers.foreground.faceRes(), kEdit);
    for (const auto& [got, want] : {std::pair(&r.layers.foreground, &f.sel.layers.foreground),
                                    std::pair(&r.layers.background, &f.sel.layers.background)}) {
        // Exactly convert.h's round trip (float files lose nothing on the way)…
        EXPECT_TRUE(sameBits(*got, latLongToCube(cubeToLatLong(*want, 4 * kEdit), kEdit)));
        // …which keeps the energy: the 8° sun on 16² faces is the hard case.
        const Rgb d = relativeDifference(got->integral(), want->integral());
        EXPECT_LT(std::max({d.r, d.g, d.b}), 0.02f);
    }
    // Where the foreground is, it comes back there: the brightest direction is the sun's.
    EXPECT_GT(glm::dot(r.layers.foreground.brightestDirection(), f.sun), std::cos(glm::radians(8.0f)));
    // The mask's 0/1 survive the round trip wherever a texel's neighbourhood agrees.
    size_t agree = 0;
    for (size_t k = 0; k < f.sel.mask.texelCount(); ++k)
        agree += (r.mask[k].r > 0.5f) == (f.sel.mask[k].r > 0.5f);
    EXPECT_GT(double(agree) / double(f.sel.mask.texelCount()), 0.99);
    ASSERT_TRUE(r.layers.context);
    expectSameContext(*r.layers.context, *f.sel.layers.context);
}

TEST(LayersIo, AnEditedLayerComesBackResampledWithTheEditVisible) {
    Fixture f;
    f.write(EnvmapLayout::Cube);
    // The user doubles the foreground in an editor that saves a 96×48 half-float lat-long.
    const std::string fgFile = layersFiles(f.base).foreground;
    const CubeMap edited = loadEnvMap(fgFile) * Rgb(2.0f);
    writeExr(fgFile, cubeToLatLong(edited, 48).image(), EnvmapLayout::LatLong, ExrPixelType::Half);

    const LayersFromFiles r = readLayers(f.sidecar());
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_EQ(r.warnings[0], fgFile +
                                 ": the foreground was written as a 16×96 cube and is now a 96×48 lat-long; "
                                 "resampled to 16² per face");
    ASSERT_EQ(r.layers.foreground.faceRes(), kEdit);
    EXPECT_TRUE(sameBits(r.layers.foreground, latLongToCube(LatLongMap(readExr(fgFile)), kEdit)));
    const Rgb d =
        relativeDifference(r.layers.foreground.integral(), 2.0f * f.sel.layers.foreground.integral());
    EXPECT_LT(std::max({d.r, d.g, d.b}), 0.03f);  // two resamplings of a sharp sun, and half floats
    EXPECT_TRUE(sameBits(r.layers.background, f.sel.layers.background));  // untouched: exact
    EXPECT_GT(glm::dot(r.layers.foreground.brightestDirection(), f.sun), std::cos(glm::radians(8.0f)));
    // Merged, the map has the foreground's light twice.
    const Rgb gain = r.layers.sum().integral() - f.env.integral();
    const Rgb dg = relativeDifference(gain, f.sel.layers.foreground.integral());
    EXPECT_LT(std::max({dg.r, dg.g, dg.b}), 0.06f);
}

TEST(LayersIo, LayersSavedAtDifferentSizesAreBothBroughtToTheEditResolution) {
    Fixture f;
    f.write(EnvmapLayout::Cube);
    const std::string bgFile = layersFiles(f.base).background;
    writeExr(bgFile, cubeToImage(resample(f.sel.layers.background, 2 * kEdit)), EnvmapLayout::Cube,
             ExrPixelType::Float);
    const LayersFromFiles r = readLayers(f.sidecar());
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("background was written as a 16×96 cube and is now a 32×192 cube"),
              std::string::npos);
    EXPECT_EQ(r.layers.background.faceRes(), kEdit);
    // Box-filtering back down a bilinear upsampling keeps the energy exactly enough.
    const Rgb d = relativeDifference(r.layers.background.integral(), f.sel.layers.background.integral());
    EXPECT_LT(std::max({d.r, d.g, d.b}), 0.01f);
}

TEST(LayersIo, ContrastAfterReadingIsContrastAfterTheSelection) {
    Fixture f;
    f.write(EnvmapLayout::Cube);
    const LayersFromFiles r = readLayers(f.sidecar());
    for (const Rgb alpha : {Rgb(0), Rgb(0.5f), Rgb(1.5f, 1.2f, 0.8f)}) {
        const ContrastResult direct = adjustContrast(f.sel.layers, alpha);
        const ContrastResult fromFiles = adjustContrast(r.layers, alpha);
        EXPECT_EQ(fromFiles.beta, direct.beta);
        EXPECT_EQ(fromFiles.clamped, direct.clamped);
        EXPECT_TRUE(sameBits(fromFiles.layers.foreground, direct.layers.foreground));
        EXPECT_TRUE(sameBits(fromFiles.layers.background, direct.layers.background));
    }
}

TEST(LayersIo, LayersWithoutContextOrMaskWriteOnlyTheMaps) {
    Fixture f;
    Layers plain = f.sel.layers;
    plain.context = nullptr;
    const std::vector<std::string> written = writeLayers(f.base, plain, nullptr, {EnvmapLayout::Cube, 0});
    EXPECT_EQ(written.size(), 3u);
    EXPECT_EQ(f.dir.list().size(), 3u);
    EXPECT_TRUE(readJson(f.sidecar())["context"].is_null());
    const LayersFromFiles r = readLayers(f.sidecar());
    EXPECT_FALSE(r.layers.context);
    EXPECT_TRUE(r.mask.empty());
    EXPECT_TRUE(sameBits(r.layers.foreground, f.sel.layers.foreground));
    EXPECT_THROW(adjustContrast(r.layers, Rgb(2)), Error);  // contrast needs the context
}

TEST(LayersIo, AWriteRemovesTheFilesOfThePreviousSetThatItDoesNotWrite) {
    Fixture f;
    const LayersFiles names = layersFiles(f.base);
    const auto listed = [&] {
        std::vector<std::string> l = f.dir.list();
        std::sort(l.begin(), l.end());
        return l;
    };
    f.write(EnvmapLayout::Cube);
    ASSERT_TRUE(fs::exists(names.mask));
    // Not named by any sidecar, though named like the set: never touched.
    std::ofstream(f.dir.file("set.notes.txt")) << "mine";

    // Without the mask: the old one goes (a reader finding it would take it for this set's).
    f.write(EnvmapLayout::Cube, /*withMask=*/false);
    EXPECT_FALSE(fs::exists(names.mask));
    EXPECT_TRUE(fs::exists(names.transportIn));
    EXPECT_TRUE(readLayers(f.sidecar()).mask.empty());
    // Without a selection: the transport files go too.
    Layers plain = f.sel.layers;
    plain.context = nullptr;
    writeLayers(f.base, plain, nullptr, {EnvmapLayout::Cube, 0});
    EXPECT_EQ(listed(),
              (std::vector<std::string>{"set.bg.exr", "set.fg.exr", "set.layers.json", "set.notes.txt"}));

    // A sidecar edited to name a file elsewhere: that file is not the set's to remove, and the
    // set's own mask, which the sidecar no longer names, is not touched either.
    f.write(EnvmapLayout::Cube);
    fs::copy_file(names.mask, f.dir.file("elsewhere.exr"));
    json side = readJson(f.sidecar());
    side["mask"]["file"] = "elsewhere.exr";
    writeJson(f.sidecar(), side);
    f.write(EnvmapLayout::Cube, /*withMask=*/false);
    EXPECT_TRUE(fs::exists(f.dir.file("elsewhere.exr")));
    EXPECT_TRUE(fs::exists(names.mask));

    // A file in the sidecar's place that is not a layers sidecar names nothing to remove.
    writeJson(f.sidecar(), json{{"format", "something-else"}, {"mask", {{"file", "set.mask.exr"}}}});
    f.write(EnvmapLayout::Cube, /*withMask=*/false);
    EXPECT_TRUE(fs::exists(names.mask));
}

TEST(LayersIo, AFailedWriteLeavesThePreviousSetAsItWas) {
    Fixture f;
    f.write(EnvmapLayout::Cube);
    const LayersFiles names = layersFiles(f.base);
    std::map<std::string, std::vector<char>> before;
    for (const std::string& n : f.dir.list()) before[n] = test::readBytes(f.dir.file(n));
    // The foreground writes fine, the background holds a NaN: nothing may change.
    Layers bad = adjustBrightness(f.sel.layers, Rgb(3));
    bad.background[7].g = std::numeric_limits<float>::quiet_NaN();
    try {
        writeLayers(f.base, bad, &f.sel.mask, {EnvmapLayout::Cube, 0});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), names.background);
        EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
    }
    ASSERT_EQ(f.dir.list().size(), before.size());  // no temporaries left
    for (const auto& [n, bytes] : before) EXPECT_EQ(test::readBytes(f.dir.file(n)), bytes) << n;
    // A target that is a folder fails before anything is renamed.
    fs::remove(names.mask);
    fs::create_directory(names.mask);
    EXPECT_THROW(writeLayers(f.base, bad.foreground, f.sel.layers.background, nullptr, &f.sel.mask, {}),
                 Error);
    EXPECT_EQ(test::readBytes(names.foreground), before["set.fg.exr"]);
}

TEST(LayersIo, WriteErrorsSayWhy) {
    Fixture f;
    const auto message = [&](const std::string& base, const CubeMap& fg, const CubeMap& bg) {
        try {
            writeLayers(base, fg, bg, nullptr, nullptr, {});
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    EXPECT_EQ(message(f.base, f.sel.layers.foreground, CubeMap(8)),
              f.base + ": the foreground (16² per face) and the background (8²) must have one resolution");
    const std::string missing = f.dir.file("no/such/folder/set");
    EXPECT_EQ(message(missing, f.sel.layers.foreground, f.sel.layers.background),
              missing + ".fg.exr: cannot write (No such file or directory)");
    EXPECT_EQ(message(f.dir.file("x/"), f.sel.layers.foreground, f.sel.layers.background),
              f.dir.file("x/") + ": the layers need a base name (out/shot writes out/shot.fg.exr, …)");
}

TEST(LayersIo, ReadErrorsNameTheFileAndWhere) {
    Fixture f;
    f.write(EnvmapLayout::Cube);
    const std::string side = f.sidecar();
    const LayersFiles names = layersFiles(f.base);
    const json good = readJson(side);

    EXPECT_EQ(readError(f.dir.file("none.layers.json")),
              f.dir.file("none.layers.json") + ": cannot open the layers file (No such file or directory)");

    std::ofstream(side) << "{\n  \"format\": \"envylight-layers\",\n  \"version\": 1,,\n}";
    EXPECT_EQ(readError(side).rfind(side + ":3:16: malformed layers file: ", 0), 0u) << readError(side);

    json j = good;
    j["format"] = "envylight-graph";
    writeJson(side, j);
    EXPECT_EQ(readError(side),
              side +
                  ": /format: expected \"envylight-layers\", found the string \"envylight-graph\": "
                  "not an envylight layers file");

    j = good;
    j["version"] = 3;
    writeJson(side, j);
    EXPECT_EQ(readError(side),
              side +
                  ": /version: the file is version 3, newer than this program, which reads up to "
                  "version 2; update envyLight to read it");

    j = good;
    j["generation"] = "xyz";
    writeJson(side, j);
    EXPECT_EQ(readError(side), side + ": /generation: expected 16 hexadecimal digits, found \"xyz\"");

    j = good;
    j["context"]["epsilonn"] = 1;
    writeJson(side, j);
    EXPECT_EQ(readError(side), side + ": /context/epsilonn: unknown key (did you mean 'epsilon'?)");

    j = good;
    j["context"]["kind"] = "auto";
    writeJson(side, j);
    EXPECT_EQ(readError(side),
              side + ": /context/kind: expected the kind as resolved, highlight or shadow, found \"auto\"");

    j = good;
    j["context"]["transport_key"] = "12345";
    writeJson(side, j);
    EXPECT_EQ(readError(side),
              side + ": /context/transport_key: expected 16 hexadecimal digits, found \"12345\"");

    j = good;
    j["context"]["t_in"]["pixels"] = json::array({json::array({10, 3}), json::array({11, 1})});
    writeJson(side, j);
    EXPECT_EQ(
        readError(side),
        side + ": /context/t_in/pixels/1: runs must be ascending and disjoint: pixel 11 comes after 12");

    j = good;
    j["context"]["strokes"]["in"][0]["radius"] = -1;
    writeJson(side, j);
    EXPECT_EQ(readError(side).rfind(side + ": /context/strokes: /in/0/radius: ", 0), 0u) << readError(side);

    j = good;
    j["foreground"]["file"] = "gone.exr";
    writeJson(side, j);
    EXPECT_EQ(readError(side),
              side + ": /foreground/file: the foreground file 'gone.exr' does not exist (looked for " +
                  f.dir.file("gone.exr") + ")");

    j = good;
    j.erase("background");
    writeJson(side, j);
    EXPECT_EQ(readError(side), side + ": /: missing key 'background'");

    // Damaged data files: a truncated EXR, a transport file of another resolution.
    writeJson(side, good);
    std::vector<char> bytes = test::readBytes(names.background);
    bytes.resize(bytes.size() / 2);
    test::writeBytes(names.background, bytes);
    const std::string corrupt = readError(side);
    EXPECT_EQ(corrupt.rfind(names.background + ": ", 0), 0u) << corrupt;
    EXPECT_TRUE(corrupt.ends_with(" (the background of " + side + ")")) << corrupt;

    f.write(EnvmapLayout::Cube);
    writeExr(names.transportIn, cubeToImage(CubeMap(4, Rgb(1))), EnvmapLayout::Cube, ExrPixelType::Float);
    EXPECT_EQ(readError(side),
              names.transportIn + ": is 4×24, but " + side +
                  " records the t̄_in at light resolution 8 (a 8×48 cube): transport files are not "
                  "for editing; write the layers again");
}

/// Copies of the files of the set at \p base, to restore some of them later.
std::map<std::string, std::vector<char>> snapshot(const std::string& base) {
    const LayersFiles n = layersFiles(base);
    std::map<std::string, std::vector<char>> files;
    for (const std::string& f : {n.sidecar, n.foreground, n.background, n.mask, n.transportIn, n.transportOut})
        if (fs::exists(f)) files[f] = test::readBytes(f);
    return files;
}

// Issue 12: a kill between WriteLayers' renames left a new foreground beside the old
// background and sidecar, and readLayers() read the mix without a word.
TEST(LayersIo, ASetTornByAnInterruptedWriteIsRefused) {
    Fixture f;
    f.write(EnvmapLayout::Cube);
    const LayersFiles names = layersFiles(f.base);
    const auto oldSet = snapshot(f.base);
    const std::string oldGeneration = readJson(f.sidecar())["generation"];
    f.write(EnvmapLayout::Cube);
    const auto newSet = snapshot(f.base);
    const std::string newGeneration = readJson(f.sidecar())["generation"];
    ASSERT_NE(oldGeneration, newGeneration) << "each write has its own generation";
    const std::string torn = " than " + f.sidecar() + " records (generation " + oldGeneration +
                             "): an interrupted or concurrent write left old and new files mixed; write the layers again";
    // Killed after the first rename: the new foreground, everything else old.
    for (const auto& [file, bytes] : oldSet)
        if (file != names.foreground) test::writeBytes(file, bytes);
    EXPECT_EQ(readError(f.sidecar()),
              names.foreground + ": the foreground was written by another write (generation " + newGeneration + ")" + torn);
    // Killed before the last rename: every data file new, the sidecar old.
    for (const auto& [file, bytes] : newSet)
        if (file != names.sidecar) test::writeBytes(file, bytes);
    EXPECT_EQ(readError(f.sidecar()),
              names.foreground + ": the foreground was written by another write (generation " + newGeneration + ")" + torn);
    // Only the transport file is new: found too.
    for (const auto& [file, bytes] : oldSet)
        if (file != names.transportOut) test::writeBytes(file, bytes);
    EXPECT_EQ(readError(f.sidecar()),
              names.transportOut + ": the t̄_out was written by another write (generation " + newGeneration + ")" + torn);
    // All old, or all new: read.
    for (const auto& [file, bytes] : oldSet) test::writeBytes(file, bytes);
    EXPECT_TRUE(sameBits(readLayers(f.sidecar()).layers.foreground, f.sel.layers.foreground));
    for (const auto& [file, bytes] : newSet) test::writeBytes(file, bytes);
    EXPECT_TRUE(sameBits(readLayers(f.sidecar()).layers.foreground, f.sel.layers.foreground));
}

TEST(LayersIo, Version1SetsAreStillReadAndEditedFilesWithoutAGenerationAreAccepted) {
    Fixture f;
    f.write(EnvmapLayout::Cube);
    const LayersFiles names = layersFiles(f.base);
    const auto stamped = snapshot(f.base);
    // A version-1 set: no generation in the sidecar or the files.
    for (const std::string& file : {names.foreground, names.background, names.mask, names.transportIn, names.transportOut}) {
        EnvmapLayout layout = EnvmapLayout::None;
        const ImageRgb img = readExr(file, &layout);
        writeExr(file, img, layout, ExrPixelType::Float);
        EXPECT_EQ(probeExr(file).strings.count(kLayersGenerationAttribute), 0u);
    }
    json side = readJson(f.sidecar());
    side["version"] = 1;
    side.erase("generation");
    writeJson(f.sidecar(), side);
    const LayersFromFiles back = readLayers(f.sidecar());
    EXPECT_TRUE(sameBits(back.layers.foreground, f.sel.layers.foreground));
    EXPECT_TRUE(sameBits(back.layers.background, f.sel.layers.background));
    ASSERT_TRUE(back.layers.context);
    expectSameContext(*back.layers.context, *f.sel.layers.context);
    // A file of a version-2 write in a version-1 set is a torn set too.
    test::writeBytes(names.background, stamped.at(names.background));
    const std::string e = readError(f.sidecar());
    EXPECT_EQ(e.rfind(names.background + ": the background was written by another write (generation ", 0), 0u) << e;
    EXPECT_NE(e.find(" records (no generation): "), std::string::npos) << e;
    // A version-2 set whose foreground an editor saved without the attribute reads.
    for (const auto& [file, bytes] : stamped) test::writeBytes(file, bytes);
    EnvmapLayout layout = EnvmapLayout::None;
    const ImageRgb edited = readExr(names.foreground, &layout);
    writeExr(names.foreground, edited, layout, ExrPixelType::Float);
    EXPECT_TRUE(sameBits(readLayers(f.sidecar()).layers.foreground, f.sel.layers.foreground));
}

TEST(LayersIo, ReferencedFilesAreTheOnesRead) {
    Fixture f;
    f.write(EnvmapLayout::LatLong);
    const LayersFiles names = layersFiles(f.base);
    const std::vector<std::string> files = layersReferencedFiles(f.sidecar());
    EXPECT_EQ(files, (std::vector<std::string>{names.foreground, names.background, names.mask,
                                               names.transportIn, names.transportOut}));
    const LayersFromFiles r = readLayers(f.sidecar());
    EXPECT_EQ(std::vector<std::string>(r.files.begin() + 1, r.files.end()), files);
    EXPECT_TRUE(layersReferencedFiles(f.dir.file("none.layers.json")).empty());
    std::ofstream(f.sidecar()) << "{ not json";
    EXPECT_TRUE(layersReferencedFiles(f.sidecar()).empty());
}

TEST(LayersIo, BaseNames) {
    test::TempDir dir;
    EXPECT_EQ(layersBaseName("out/shot.0001.layers.json"), "out/shot.0001");
    EXPECT_EQ(layersBaseName("out/layers/"), "out/layers/layers");
    EXPECT_EQ(layersBaseName(dir.path().string()), (dir.path() / "layers").string());
    EXPECT_EQ(layersBaseName("out/shot.0001"), "out/shot.0001");
    const LayersFiles n = layersFiles("out/shot");
    EXPECT_EQ(n.sidecar, "out/shot.layers.json");
    EXPECT_EQ(n.foreground, "out/shot.fg.exr");
    EXPECT_EQ(n.background, "out/shot.bg.exr");
    EXPECT_EQ(n.mask, "out/shot.mask.exr");
    EXPECT_EQ(n.transportIn, "out/shot.t_in.exr");
    EXPECT_EQ(n.transportOut, "out/shot.t_out.exr");
}

}  // namespace
}  // namespace envy
