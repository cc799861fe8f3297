#include "core/edit/layers_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>

#include "core/edit/stroke_transport.h"
#include "core/envmap/convert.h"
#include "core/envmap/envmap_io.h"
#include "core/image/exr_io.h"
#include "core/scene/json_check.h"
#include "core/util/error.h"
#include "core/util/hash.h"
#include "core/util/temp_files.h"

namespace envy {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr std::string_view kSidecarSuffix = ".layers.json";

const char* layoutName(EnvmapLayout l) { return l == EnvmapLayout::Cube ? "cube" : "latlong"; }

/// "64×32 lat-long", "16×96 cube": a file as people describe it.
std::string describeFile(EnvmapLayout l, int width, int height) {
    return std::to_string(width) + "×" + std::to_string(height) +
           (l == EnvmapLayout::Cube ? " cube" : " lat-long");
}

// ---------------------------------------------------------------------------------------------
// Writing

/// The temporaries of a set being written, renamed onto their targets together by commit()
/// (in the order reserved) and removed by the destructor if they were not.
class PendingFiles {
public:
    PendingFiles() = default;
    PendingFiles(const PendingFiles&) = delete;
    PendingFiles& operator=(const PendingFiles&) = delete;
    ~PendingFiles() {
        for (const File& f : files_) {
            if (!f.renamed) std::remove(f.temp.c_str());
            unregisterTempFile(f.temp);
        }
    }

    /// A fresh, empty file beside \p target (so the rename never crosses file systems).
    /// O_EXCL makes the name ours even when several writers race; 0666 lets the umask decide.
    std::string reserve(const std::string& target) {
        static std::atomic<unsigned> counter{0};
        const fs::path t(target);
        sweepAbandonedTempsOnce(t.parent_path().string());  // what killed writes left here
        const std::string prefix =
            (t.parent_path() / ("." + t.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-"))
                .string();
        for (int attempt = 0; attempt < 100; ++attempt) {
            const std::string name = prefix + std::to_string(counter.fetch_add(1));
            const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
            if (fd >= 0) {
                ::close(fd);
                files_.push_back({target, name, false});
                registerTempFile(name);  // removed on SIGINT/SIGTERM/SIGHUP
                return name;
            }
            if (errno != EEXIST)
                throw Error(target, std::string("cannot write (") + std::strerror(errno) + ")");
        }
        throw Error(target, "cannot write (no free temporary file name)");
    }

    /// Renames every temporary onto its target. What can be checked beforehand is, so that a
    /// failure renames nothing; a rename failing after others succeeded is reported.
    void commit() {
        for (const File& f : files_) {
            std::error_code ec;
            if (fs::is_directory(f.target, ec))
                throw Error(f.target, "cannot write (a folder has that name)");
        }
        for (File& f : files_) {
            if (std::rename(f.temp.c_str(), f.target.c_str()) != 0)
                throw Error(f.target,
                            std::string("cannot write (rename failed: ") + std::strerror(errno) + ")");
            f.renamed = true;
        }
    }

private:
    struct File {
        std::string target, temp;
        bool renamed;
    };
    std::vector<File> files_;
};

/// A fresh id for one write of a set: 16 hex digits, from the random device, the clock and
/// the process, so that two writes (even of two processes at one instant) differ.
std::string newGeneration() {
    std::random_device rd;
    const uint64_t r = (uint64_t(rd()) << 32) ^ uint64_t(rd());
    const uint64_t t = uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
    return hex64(r ^ (t * 0x9e3779b97f4a7c15ull) ^ (uint64_t(::getpid()) << 17));
}

/// Writes \p img as a float EXR, stamped with \p generation, to a temporary of \p target;
/// errors name the target.
void writeExrPending(PendingFiles& pending, const std::string& target, const ImageRgb& img,
                     EnvmapLayout layout, const std::string& generation) {
    const std::string temp = pending.reserve(target);
    try {
        writeExr(temp, img, layout, ExrPixelType::Float, ExrCompression::Zip,
                 {{kLayersGenerationAttribute, generation}});
    } catch (const Error& e) {
        throw Error(target, e.what_only());
    }
}

/// Writes one editor-facing map (Lf, Lb, mask) and returns its sidecar entry.
ordered_json writeMapFile(PendingFiles& pending, const std::string& target, const CubeMap& map,
                          const LayersWriteOptions& o, const std::string& generation) {
    const ImageRgb img =
        o.layout == EnvmapLayout::Cube ? cubeToImage(map) : cubeToLatLong(map, o.latLongHeight).image();
    writeExrPending(pending, target, img, o.layout, generation);
    return ordered_json{{"file", fs::path(target).filename().string()},
                        {"layout", layoutName(o.layout)},
                        {"width", img.width},
                        {"height", img.height}};
}

/// Writes the rows of \p t as a float cube at the light resolution; returns the entry, or
/// null for a stroke without rows.
ordered_json writeTransportFile(PendingFiles& pending, const std::string& target, const StrokeTransport& t,
                                const std::string& base, const char* what, const std::string& generation) {
    if (t.rows.empty()) return nullptr;
    const int n = t.lightFaceRes;
    if (n <= 0 || t.rows.size() != size_t(kFaceCount) * size_t(n) * size_t(n))
        throw Error(base, std::string(what) + " holds " + std::to_string(t.rows.size()) +
                              " transport rows, not 6·N² for its light resolution " + std::to_string(n));
    ordered_json runs = ordered_json::array();
    for (size_t i = 0; i < t.pixels.size();) {
        if (i > 0 && t.pixels[i] <= t.pixels[i - 1])
            throw Error(base, std::string(what) + "'s pixels are not in ascending order");
        size_t j = i + 1;
        while (j < t.pixels.size() && t.pixels[j] == t.pixels[j - 1] + 1) ++j;
        runs.push_back({t.pixels[i], j - i});  // [first, count]: strokes cover runs of a row
        i = j;
    }
    CubeMap rows(n);
    std::copy(t.rows.begin(), t.rows.end(), rows.texels().begin());
    writeExrPending(pending, target, cubeToImage(rows), EnvmapLayout::Cube, generation);
    return ordered_json{{"file", fs::path(target).filename().string()},
                        {"light_face_res", n},
                        {"density_face_res", t.density.faceRes()},
                        {"pixels", std::move(runs)}};
}

float finite(float v, const std::string& base, const char* name) {
    if (!std::isfinite(v)) throw Error(base, std::string("the selection's ") + name + " is not finite");
    return v;
}

ordered_json rgbJson(const Rgb& c, const std::string& base, const char* name) {
    return ordered_json::array({finite(c.r, base, name), finite(c.g, base, name), finite(c.b, base, name)});
}

/// JSON as people read it: an object one key a line, an array that holds no object on one
/// line ("points": [[12.5, 4], [13, 5]]), and numbers that are floats as the shortest text
/// that reads back as the same float (0.9, not 0.8999999761581421). Read through a double,
/// that text still gives the float exactly: 53 ≥ 2·24 + 2 bits make double rounding exact.
void appendJson(std::string& out, const ordered_json& j, int indent) {
    const auto holdsObject = [](const ordered_json& a) {
        for (const auto& e : a)
            if (e.is_object()) return true;
        return false;
    };
    const std::string pad(size_t(indent + 2), ' ');
    if (j.is_object() && !j.empty()) {
        out += "{\n";
        size_t i = 0;
        for (auto it = j.begin(); it != j.end(); ++it, ++i) {
            out += pad + ordered_json(it.key()).dump() + ": ";
            appendJson(out, it.value(), indent + 2);
            out += i + 1 < j.size() ? ",\n" : "\n";
        }
        out += std::string(size_t(indent), ' ') + "}";
    } else if (j.is_array() && holdsObject(j)) {
        out += "[\n";
        for (size_t i = 0; i < j.size(); ++i) {
            out += pad;
            appendJson(out, j[i], indent + 2);
            out += i + 1 < j.size() ? ",\n" : "\n";
        }
        out += std::string(size_t(indent), ' ') + "]";
    } else if (j.is_array()) {
        out += "[";
        for (size_t i = 0; i < j.size(); ++i) {
            if (i) out += ", ";
            appendJson(out, j[i], indent);
        }
        out += "]";
    } else if (j.is_number_float() && double(float(j.get<double>())) == j.get<double>()) {
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, float(j.get<double>()));
        out.append(buf, r.ptr);
    } else {
        out += j.dump();
    }
}

// ---------------------------------------------------------------------------------------------
// Reading

json parseSidecar(const std::string& path, const std::string& text) {
    return parseJsonText(path, text, "malformed layers file: ");
}

int checkFormatAndVersion(const JsonField& root) {
    if (!root.value().is_object()) root.fail("expected an object, found " + describeJson(root.value()));
    if (!root.has("format")) root.fail("missing key 'format': not an envylight layers file");
    const JsonField format = root["format"];
    if (!format.value().is_string() || format.value().get<std::string>() != kLayersFormat)
        format.fail(std::string("expected \"") + kLayersFormat + "\", found " + describeJson(format.value()) +
                    ": not an envylight layers file");
    if (!root.has("version")) root.fail("missing key 'version'");
    const JsonField version = root["version"];
    const long long v = version.asInteger();
    if (v > kLayersFormatVersion)
        version.fail("the file is version " + std::to_string(v) +
                     ", newer than this program, which reads up to version " +
                     std::to_string(kLayersFormatVersion) + "; update envyLight to read it");
    if (v < 1) version.fail("version must be at least 1, found " + std::to_string(v));
    return int(v);
}

/// Version 1 → 2: a version-1 set has no generation; null says so, and its files must then
/// carry none either (a file that does was written by a version-2 write: the set is torn).
json upgradeV1ToV2(json doc) {
    doc["version"] = 2;
    doc["generation"] = nullptr;
    return doc;
}

/// Older versions are upgraded one JSON → JSON step per version before anything reads the
/// document (as the graph and scene loaders do).
json upgradeSidecar(json doc, int version) {
    if (version == 1) doc = upgradeV1ToV2(std::move(doc));
    return doc;
}

/// The sidecar's generation; nullopt for a set written before generations (version 1).
std::optional<std::string> readGeneration(const JsonField& root) {
    if (!root.has("generation")) root.fail("missing key 'generation'");
    const JsonField g = root["generation"];
    if (g.value().is_null()) return std::nullopt;
    const std::string s = g.asString();
    if (s.size() != 16 || s.find_first_not_of("0123456789abcdef") != std::string::npos)
        g.fail("expected 16 hexadecimal digits, found \"" + s + "\"");
    return s;
}

/// Fails unless file \p path belongs to the write the sidecar records: its generation
/// attribute must be the sidecar's. A file without one is accepted (an editor that saved it
/// may have dropped the attribute; that is the §6 workflow, not a torn write).
void checkGeneration(const std::string& path, const std::optional<std::string>& expected, const std::string& role,
                     const std::string& sidecar) {
    const ExrInfo info = probeExr(path);
    const auto it = info.strings.find(kLayersGenerationAttribute);
    if (it == info.strings.end() || (expected && it->second == *expected)) return;
    throw Error(path, "the " + role + " was written by another write (generation " + it->second + ") than " +
                          sidecar + " records (" + (expected ? "generation " + *expected : "no generation") +
                          "): an interrupted or concurrent write left old and new files mixed; write the "
                          "layers again");
}

int requiredInt(const JsonField& f, const char* key, long long lo, long long hi) {
    if (!f.has(key)) f.fail(std::string("missing key '") + key + "'");
    return int(f.integer(key, 0, lo, hi));
}

const JsonField requiredMember(const JsonField& f, const char* key) {
    if (!f.has(key)) f.fail(std::string("missing key '") + key + "'");
    return f[key];
}

/// A file the sidecar names: relative names are beside the sidecar.
std::string resolveBeside(const std::string& sidecar, const std::string& name) {
    const fs::path p(name);
    if (p.is_absolute()) return p.lexically_normal().string();
    return (fs::path(sidecar).parent_path() / p).lexically_normal().string();
}

/// The "file" member of \p f, resolved, which must exist.
std::string existingFile(const JsonField& f, const std::string& sidecar, const std::string& role) {
    const JsonField file = requiredMember(f, "file");
    const std::string name = file.asString();
    if (name.empty()) file.fail("the " + role + " file has no name");
    const std::string path = resolveBeside(sidecar, name);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        file.fail("the " + role + " file '" + name + "' " +
                  (fs::exists(path, ec) ? "is not a file" : "does not exist") + " (looked for " + path + ")");
    return path;
}

/// Rethrows a failure reading \p role's file, saying which set it belongs to.
[[noreturn]] void rethrowFor(const Error& e, const std::string& role, const std::string& sidecar) {
    throw Error(e.where(), e.what_only() + " (the " + role + " of " + sidecar + ")");
}

/// An editor-facing map (Lf, Lb, mask) at the edit resolution \p faceRes.
CubeMap readMapFile(const JsonField& f, const std::string& sidecar, const std::string& role, int faceRes,
                    const std::optional<std::string>& generation, LayersFromFiles& out) {
    f.requireObject({"file", "layout", "width", "height"});
    const std::string layout = requiredMember(f, "layout").asString();
    if (layout != "latlong" && layout != "cube")
        f["layout"].fail("expected \"latlong\" or \"cube\", found \"" + layout + "\"");
    const EnvmapLayout written = layout == "cube" ? EnvmapLayout::Cube : EnvmapLayout::LatLong;
    const int width = requiredInt(f, "width", 1, 1 << 20), height = requiredInt(f, "height", 1, 1 << 20);
    const std::string path = existingFile(f, sidecar, role);
    EnvMapFile file;
    try {
        file = readEnvMap(path, faceRes);
    } catch (const Error& e) {
        rethrowFor(e, role, sidecar);
    }
    checkGeneration(path, generation, role, sidecar);
    out.files.push_back(path);
    // A lat-long set is always resampled (that is what lat-long means here); say so only
    // when the editor saved the file differently from how it was written.
    if (file.layout != written || file.width != width || file.height != height)
        out.warnings.push_back(path + ": the " + role + " was written as a " +
                               describeFile(written, width, height) + " and is now a " +
                               describeFile(file.layout, file.width, file.height) + "; resampled to " +
                               std::to_string(faceRes) + "² per face");
    return std::move(file.map);
}

/// [[first, count], …] → ascending pixel indices.
std::vector<uint32_t> readPixelRuns(const JsonField& runs) {
    runs.requireArray();
    std::vector<uint32_t> pixels;
    long long next = 0;  // the first pixel the next run may start at
    for (size_t i = 0; i < runs.value().size(); ++i) {
        const JsonField r = runs.at(i);
        if (!r.value().is_array() || r.value().size() != 2)
            r.fail("expected a run [first pixel, count], found " + describeJson(r.value()));
        const long long first = r.at(0).asInteger(), count = r.at(1).asInteger();
        if (first < next)
            r.fail("runs must be ascending and disjoint: pixel " + std::to_string(first) + " comes after " +
                   std::to_string(next - 1));
        if (count < 1) r.at(1).fail("a run holds at least one pixel");
        if (first + count > (1ll << 32)) r.fail("pixel index beyond 2³²");
        for (long long p = first; p < first + count; ++p) pixels.push_back(uint32_t(p));
        next = first + count;
    }
    return pixels;
}

/// t̄_in or t̄_out: the pixels, the exact rows from their file and the density recomputed.
StrokeTransport readTransport(const JsonField& t, const std::string& sidecar, const std::string& role,
                              const std::optional<std::string>& generation, LayersFromFiles& out) {
    StrokeTransport st;
    if (t.value().is_null()) return st;
    t.requireObject({"file", "light_face_res", "density_face_res", "pixels"});
    st.lightFaceRes = requiredInt(t, "light_face_res", 1, 4096);
    const int densityRes = requiredInt(t, "density_face_res", 0, 16384);
    st.pixels = readPixelRuns(requiredMember(t, "pixels"));
    const std::string path = existingFile(t, sidecar, role);
    ImageRgb img;
    try {
        img = readExr(path);
    } catch (const Error& e) {
        rethrowFor(e, role, sidecar);
    }
    checkGeneration(path, generation, role, sidecar);
    out.files.push_back(path);
    const int n = st.lightFaceRes;
    if (img.width != n || img.height != 6 * n)
        throw Error(path, "is " + std::to_string(img.width) + "×" + std::to_string(img.height) + ", but " +
                              sidecar + " records the " + role + " at light resolution " + std::to_string(n) +
                              " (a " + std::to_string(n) + "×" + std::to_string(6 * n) +
                              " cube): transport files are not for editing; write the layers again");
    const CubeMap rows = cubeFromImage(img);
    st.rows.assign(rows.texels().begin(), rows.texels().end());
    if (densityRes > 0 && densityRes < n && n % densityRes != 0)
        t["density_face_res"].fail("the light resolution " + std::to_string(n) + " is not a multiple of " +
                                   std::to_string(densityRes) + " (a coarser density sums whole light texels)");
    if (densityRes > 0) {
        try {
            st.density = transportDensity(st.rows, n, densityRes);  // as averageTransport() made it
        } catch (const Error& e) {
            t["density_face_res"].fail(e.what_only());
        }
    }
    return st;
}

FeatureKind readKind(const JsonField& c, const std::string& sidecar) {
    const JsonField f = requiredMember(c, "kind");
    const std::string s = f.asString();
    if (s == "auto") f.fail("expected the kind as resolved, highlight or shadow, found \"auto\"");
    return parseFeatureKind(s, sidecar + ": /context/kind");
}

uint64_t readTransportKey(const JsonField& c) {
    const JsonField f = requiredMember(c, "transport_key");
    const std::string s = f.asString();
    if (s.size() != 16 || s.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
        f.fail("expected 16 hexadecimal digits, found \"" + s + "\"");
    return std::stoull(s, nullptr, 16);
}

std::shared_ptr<const SelectionContext> readContext(const JsonField& c, const std::string& sidecar,
                                                    const std::optional<std::string>& generation,
                                                    LayersFromFiles& out) {
    if (c.value().is_null()) return nullptr;
    c.requireObject({"kind", "channels", "epsilon", "eps_scale", "mean_intensity", "mean_albedo",
                     "rendered_in", "rendered_out", "transport_key", "strokes", "t_in", "t_out"});
    auto ctx = std::make_shared<SelectionContext>();
    ctx->kind = readKind(c, sidecar);
    ctx->channels =
        parseChannelMode(requiredMember(c, "channels").asString(), sidecar + ": /context/channels");
    constexpr double kInf = std::numeric_limits<double>::infinity();
    ctx->epsilon = float(c.requiredNumber("epsilon", 0, kInf));
    ctx->epsScale = float(c.requiredNumber("eps_scale", 0, kInf));
    ctx->meanIntensity = float(c.requiredNumber("mean_intensity", 0, kInf));
    ctx->meanAlbedo = float(c.requiredNumber("mean_albedo", 0, kInf));
    ctx->renderedIn = c.requiredVec3("rendered_in");
    ctx->renderedOut = c.requiredVec3("rendered_out");
    ctx->transportKey = readTransportKey(c);
    ctx->strokes = strokesFromJson(requiredMember(c, "strokes").value(), sidecar + ": /context/strokes");
    ctx->in = readTransport(requiredMember(c, "t_in"), sidecar, "t̄_in", generation, out);
    ctx->out = readTransport(requiredMember(c, "t_out"), sidecar, "t̄_out", generation, out);
    return ctx;
}

/// The files of the set a previous write left at \p names that this write does not write
/// (\p written): those the old sidecar names that are also among the set's own names
/// (B.mask.exr, …). Only an envylight-layers sidecar counts, and a file it names elsewhere
/// (a sidecar edited by hand to point at another folder) is never among them: a write
/// removes only what an earlier write in the same place wrote.
std::vector<std::string> staleFiles(const LayersFiles& names, const std::vector<std::string>& written) {
    std::vector<std::string> stale;
    {
        std::ifstream in(names.sidecar, std::ios::binary);
        if (!in) return stale;  // no previous set
        const json doc = json::parse(in, nullptr, /*allow_exceptions=*/false);
        if (!doc.is_object() || doc.value("format", json()) != kLayersFormat) return stale;
    }
    const auto normal = [](const std::string& p) { return fs::path(p).lexically_normal().string(); };
    const std::string own[] = {names.foreground, names.background, names.mask, names.transportIn,
                               names.transportOut};
    for (const std::string& old : layersReferencedFiles(names.sidecar)) {
        const auto same = [&](const std::string& f) { return normal(f) == old; };
        if (std::any_of(std::begin(own), std::end(own), same) &&
            std::none_of(written.begin(), written.end(), same) &&
            std::none_of(stale.begin(), stale.end(), [&](const std::string& f) { return f == old; }))
            stale.push_back(old);
    }
    return stale;
}

}  // namespace

LayersFiles layersFiles(const std::string& base) {
    return {base + std::string(kSidecarSuffix),
            base + ".fg.exr",
            base + ".bg.exr",
            base + ".mask.exr",
            base + ".t_in.exr",
            base + ".t_out.exr"};
}

std::string layersBaseName(const std::string& path) {
    if (path.size() >= kSidecarSuffix.size() && path.ends_with(kSidecarSuffix))
        return path.substr(0, path.size() - kSidecarSuffix.size());
    if (!path.empty() && path.back() == '/') return path + "layers";
    std::error_code ec;
    if (!path.empty() && fs::is_directory(path, ec)) return (fs::path(path) / "layers").string();
    return path;
}

std::vector<std::string> writeLayers(const std::string& base, const CubeMap& fg, const CubeMap& bg,
                                     const SelectionContext* context, const CubeMap* mask,
                                     const LayersWriteOptions& o) {
    if (base.empty() || fs::path(base).filename().empty())
        throw Error(base.empty() ? std::string("layers") : base,
                    "the layers need a base name (out/shot writes out/shot.fg.exr, …)");
    if (o.layout != EnvmapLayout::LatLong && o.layout != EnvmapLayout::Cube)
        throw Error(base, "layers are written as lat-long or cube maps");
    if (fg.empty() || fg.faceRes() != bg.faceRes())
        throw Error(base, "the foreground (" + std::to_string(fg.faceRes()) +
                              "² per face) and the background (" + std::to_string(bg.faceRes()) +
                              "²) must have one resolution");
    if (mask && mask->faceRes() != fg.faceRes())
        throw Error(base, "the mask is " + std::to_string(mask->faceRes()) + "² per face, the layers " +
                              std::to_string(fg.faceRes()) + "²");
    const LayersFiles names = layersFiles(base);
    PendingFiles pending;
    std::vector<std::string> written{names.foreground, names.background};

    // One id for this write, in every file and in the sidecar: renames are one at a time, so a
    // kill between two leaves a mix that readLayers() must recognise (issue 12).
    const std::string generation = newGeneration();
    ordered_json doc{{"format", kLayersFormat},
                     {"version", kLayersFormatVersion},
                     {"generation", generation},
                     {"face_res", fg.faceRes()}};
    doc["foreground"] = writeMapFile(pending, names.foreground, fg, o, generation);
    doc["background"] = writeMapFile(pending, names.background, bg, o, generation);
    if (mask) {
        doc["mask"] = writeMapFile(pending, names.mask, *mask, o, generation);
        written.push_back(names.mask);
    }
    if (context) {
        const SelectionContext& c = *context;
        ordered_json ctx;
        ctx["kind"] = toString(c.kind);
        ctx["channels"] = toString(c.channels);
        ctx["epsilon"] = finite(c.epsilon, base, "ε");
        ctx["eps_scale"] = finite(c.epsScale, base, "ε scale");
        ctx["mean_intensity"] = finite(c.meanIntensity, base, "L̄");
        ctx["mean_albedo"] = finite(c.meanAlbedo, base, "ρ̄");
        ctx["rendered_in"] = rgbJson(c.renderedIn, base, "in-stroke colour");
        ctx["rendered_out"] = rgbJson(c.renderedOut, base, "out-stroke colour");
        // Hex, not a JSON number: readers that hold numbers as doubles keep 53 bits only.
        ctx["transport_key"] = hex64(c.transportKey);
        ctx["strokes"] = ordered_json(strokesToJson(c.strokes));
        ctx["t_in"] = writeTransportFile(pending, names.transportIn, c.in, base, "t̄_in", generation);
        ctx["t_out"] = writeTransportFile(pending, names.transportOut, c.out, base, "t̄_out", generation);
        if (!c.in.rows.empty()) written.push_back(names.transportIn);
        if (!c.out.rows.empty()) written.push_back(names.transportOut);
        doc["context"] = std::move(ctx);
    } else {
        doc["context"] = nullptr;
    }

    std::string text;
    appendJson(text, doc, 0);
    text += "\n";
    const std::string temp = pending.reserve(names.sidecar);
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        out << text;
        out.close();
        if (!out) throw Error(names.sidecar, std::string("cannot write (") + std::strerror(errno) + ")");
    }
    written.push_back(names.sidecar);
    // Found before the old sidecar is replaced; removed after, so that a reader never finds
    // a sidecar naming a file that is gone.
    const std::vector<std::string> stale = staleFiles(names, written);
    // Data files first, the sidecar last: a reader that sees the new sidecar sees new data.
    pending.commit();
    for (const std::string& f : stale) {
        std::error_code ec;
        if (fs::is_directory(fs::symlink_status(f, ec))) continue;  // not a file a write made
        if (!fs::remove(f, ec) && ec)
            throw Error(f, "cannot remove this file of the previous set (" + ec.message() +
                               "); the new set, which does not write it, is in place");
    }
    return written;
}

std::vector<std::string> writeLayers(const std::string& base, const Layers& layers, const CubeMap* mask,
                                     const LayersWriteOptions& options) {
    return writeLayers(base, layers.foreground, layers.background, layers.context.get(), mask, options);
}

LayersFromFiles readLayers(const std::string& sidecar) {
    std::string text;
    {
        std::ifstream in(sidecar, std::ios::binary);
        if (!in)
            throw Error(sidecar, std::string("cannot open the layers file (") + std::strerror(errno) + ")");
        std::ostringstream s;
        s << in.rdbuf();
        text = s.str();
    }
    json doc = parseSidecar(sidecar, text);
    const int version = checkFormatAndVersion(JsonField(doc, sidecar));
    doc = upgradeSidecar(std::move(doc), version);
    const JsonField root(doc, sidecar);
    root.requireObject(
        {"format", "version", "generation", "face_res", "foreground", "background", "mask", "context"});
    const std::optional<std::string> generation = readGeneration(root);
    const int faceRes = requiredInt(root, "face_res", 1, 16384);

    LayersFromFiles out;
    out.files.push_back(sidecar);
    // Lf and Lb are each brought to the edit resolution, so one the editor saved at another
    // size still adds up with the other (L = Lf + Lb at one resolution).
    out.layers.foreground =
        readMapFile(requiredMember(root, "foreground"), sidecar, "foreground", faceRes, generation, out);
    out.layers.background =
        readMapFile(requiredMember(root, "background"), sidecar, "background", faceRes, generation, out);
    if (root.has("mask") && !root["mask"].value().is_null())
        out.mask = readMapFile(root["mask"], sidecar, "mask", faceRes, generation, out);
    out.layers.context = readContext(requiredMember(root, "context"), sidecar, generation, out);
    return out;
}

std::vector<std::string> layersReferencedFiles(const std::string& sidecar) {
    std::vector<std::string> files;
    try {
        std::ifstream in(sidecar, std::ios::binary);
        if (!in) return files;
        const json doc = json::parse(in, nullptr, /*allow_exceptions=*/false);
        if (!doc.is_object()) return files;
        const auto add = [&](const json& entry) {
            if (entry.is_object() && entry.contains("file") && entry["file"].is_string() &&
                !entry["file"].get<std::string>().empty())
                files.push_back(resolveBeside(sidecar, entry["file"].get<std::string>()));
        };
        for (const char* key : {"foreground", "background", "mask"})
            if (doc.contains(key)) add(doc[key]);
        if (doc.contains("context") && doc["context"].is_object())
            for (const char* key : {"t_in", "t_out"})
                if (doc["context"].contains(key)) add(doc["context"][key]);
    } catch (...) {
        files.clear();  // unreadable: readLayers() will say why when the node runs
    }
    return files;
}

}  // namespace envy
