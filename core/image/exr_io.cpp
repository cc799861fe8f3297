#include "core/image/exr_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputPart.h>
#include <OpenEXR/ImfMultiPartInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <thread>

#include "core/image/atomic_write.h"
#include "core/image/image_checks.h"
#include "core/image/primaries.h"
#include "core/util/error.h"

namespace envy {

namespace {

constexpr const char* kCompressionNames[] = {"none",  "rle", "zips", "zip",  "piz",
                                             "pxr24", "b44", "b44a", "dwaa", "dwab"};
static_assert(std::size(kCompressionNames) == size_t(Imf::NUM_COMPRESSION_METHODS));

// Corrupt headers can claim absurd sizes; refuse before allocating (2^28 RGB float pixels = 3 GiB).
constexpr int64_t kMaxPixels = int64_t(1) << 28;

/// OpenEXR decodes chunks in parallel on its own thread pool, which is empty unless asked for.
int exrThreads() {
    static const int n = [] {
        if (Imf::globalThreadCount() == 0)
            Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency())));
        return Imf::globalThreadCount();
    }();
    return n;
}

/// Fails early, with a plain message, for what OpenEXR would report cryptically.
void checkIsExr(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw Error(path, "cannot open (it is a directory)");
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(path, std::string("cannot open (") + std::strerror(errno) + ")");
    unsigned char magic[4] = {0, 0, 0, 0};
    const size_t n = std::fread(magic, 1, 4, f);
    std::fclose(f);
    const unsigned char exrMagic[4] = {0x76, 0x2f, 0x31, 0x01};
    if (n < 4 || std::memcmp(magic, exrMagic, 4) != 0)
        throw Error(path, n == 0 ? "not an OpenEXR file (the file is empty)"
                                 : "not an OpenEXR file (wrong magic number)");
}

Error corrupt(const std::string& path, const std::exception& e) {
    return Error(path, std::string("truncated or corrupt EXR file (") + e.what() + ")");
}

bool isDeep(const Imf::Header& h) { return h.hasType() && Imf::isDeepData(h.type()); }

const char* pixelTypeName(Imf::PixelType t) {
    switch (t) {
        case Imf::HALF:
            return "half";
        case Imf::FLOAT:
            return "float";
        case Imf::UINT:
            return "uint";
        default:
            return "unknown";
    }
}

/// Which channels of a part hold the colour: "<prefix>R/G/B", or "<prefix>Y" (+ RY/BY).
struct ChannelPick {
    std::string prefix;  ///< "" or "layer."
    bool r = false, g = false, b = false, y = false, chroma = false;
    bool rgb() const { return r || g || b; }
};

std::optional<ChannelPick> pickChannels(const Imf::ChannelList& channels) {
    auto has = [&](const std::string& name) { return channels.findChannel(name) != nullptr; };
    auto at = [&](const std::string& prefix) -> std::optional<ChannelPick> {
        ChannelPick p;
        p.prefix = prefix;
        p.r = has(prefix + "R"), p.g = has(prefix + "G"), p.b = has(prefix + "B"), p.y = has(prefix + "Y");
        p.chroma = has(prefix + "RY") || has(prefix + "BY");
        if (p.rgb() || p.y) return p;
        return std::nullopt;
    };
    if (auto p = at("")) return p;
    std::set<std::string> layers;  // sorted, so the choice is deterministic
    channels.layers(layers);
    for (const std::string& layer : layers)
        if (auto p = at(layer + ".")) return p;
    return std::nullopt;
}

std::string channelNames(const Imf::ChannelList& channels) {
    std::string s;
    for (auto it = channels.begin(); it != channels.end(); ++it)
        s += (s.empty() ? "" : ", ") + std::string(it.name());
    return s.empty() ? "no channels" : s;
}

EnvmapLayout layoutOf(const Imf::Header& h) {
    if (!Imf::hasEnvmap(h)) return EnvmapLayout::None;
    return Imf::envmap(h) == Imf::ENVMAP_CUBE ? EnvmapLayout::Cube : EnvmapLayout::LatLong;
}

Chromaticities chromaticitiesOf(const Imf::Header& h) {
    Chromaticities c;
    if (!Imf::hasChromaticities(h)) return c;
    const Imf::Chromaticities& f = Imf::chromaticities(h);
    c.red = {f.red.x, f.red.y}, c.green = {f.green.x, f.green.y};
    c.blue = {f.blue.x, f.blue.y}, c.white = {f.white.x, f.white.y};
    return c;
}

void checkSize(const std::string& path, int64_t w, int64_t h) {
    if (w <= 0 || h <= 0 || w * h > kMaxPixels)
        throw Error(path, "truncated or corrupt EXR file (data window " + std::to_string(w) + "×" +
                              std::to_string(h) + " is empty or too large)");
}

/// Luminance-chroma (Y/RY/BY) files: RgbaInputFile reconstructs RGB from the subsampled chroma.
ImageRgb readLuminanceChroma(const std::string& path, const std::string& prefix) {
    const std::string layer = prefix.empty() ? prefix : prefix.substr(0, prefix.size() - 1);
    Imf::RgbaInputFile in(path.c_str(), layer, exrThreads());
    const Imath::Box2i dw = in.dataWindow();
    const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
    checkSize(path, w, h);
    std::vector<Imf::Rgba> rgba(size_t(w * h));
    in.setFrameBuffer(rgba.data() - dw.min.x - dw.min.y * w, 1, size_t(w));
    in.readPixels(dw.min.y, dw.max.y);
    ImageRgb img{int(w), int(h)};
    for (size_t i = 0; i < rgba.size(); ++i)
        img.pixels[i] = Rgb(float(rgba[i].r), float(rgba[i].g), float(rgba[i].b));
    return img;
}

ImageRgb readPart(const std::string& path, Imf::MultiPartInputFile& file, int part, const ChannelPick& pick) {
    Imf::InputPart in(file, part);
    const Imath::Box2i dw = in.header().dataWindow();
    const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
    checkSize(path, w, h);
    ImageRgb img{int(w), int(h)};

    const std::string& p = pick.prefix;
    for (const char* c : {"R", "G", "B", "Y"}) {
        const Imf::Channel* ch = in.header().channels().findChannel(p + c);
        if (ch && (ch->xSampling != 1 || ch->ySampling != 1))
            throw Error(path, "channel " + p + c + " is subsampled (" + std::to_string(ch->xSampling) + "×" +
                                  std::to_string(ch->ySampling) +
                                  "); only full-resolution RGB or Y is supported");
    }
    // Decode straight into the interleaved Rgb pixels; OpenEXR converts half/uint to float.
    // Slice::Make offsets the base pointer by the data window's origin, which may be anywhere.
    char* base = reinterpret_cast<char*>(img.pixels.data());
    const size_t xs = sizeof(Rgb), ys = sizeof(Rgb) * size_t(w);
    Imf::FrameBuffer fb;
    if (pick.rgb()) {
        // A missing one of R, G, B is left at its fill value, 0.
        if (pick.r) fb.insert(p + "R", Imf::Slice::Make(Imf::FLOAT, base + 0 * sizeof(float), dw, xs, ys));
        if (pick.g) fb.insert(p + "G", Imf::Slice::Make(Imf::FLOAT, base + 1 * sizeof(float), dw, xs, ys));
        if (pick.b) fb.insert(p + "B", Imf::Slice::Make(Imf::FLOAT, base + 2 * sizeof(float), dw, xs, ys));
    } else {
        fb.insert(p + "Y", Imf::Slice::Make(Imf::FLOAT, base, dw, xs, ys));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    if (!pick.rgb())
        for (Rgb& px : img.pixels) px.g = px.b = px.r;
    return img;
}

void toRec709(ImageRgb& img, const Chromaticities& c) {
    if (c.isRec709()) return;
    const glm::mat3 m(rgbToRec709(c));
    for (Rgb& px : img.pixels) px = m * px;
}

Imf::Compression toImf(ExrCompression c) { return Imf::Compression(int(c)); }

}  // namespace

const char* exrCompressionName(ExrCompression c) {
    const int i = int(c);
    return i >= 0 && i < int(std::size(kCompressionNames)) ? kCompressionNames[i] : "unknown";
}

std::optional<ExrCompression> parseExrCompression(const std::string& name) {
    std::string lower(name);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char ch) { return char(std::tolower(ch)); });
    for (size_t i = 0; i < std::size(kCompressionNames); ++i)
        if (lower == kCompressionNames[i]) return ExrCompression(int(i));
    return std::nullopt;
}

ImageRgb readExr(const std::string& path, EnvmapLayout* layout) {
    checkIsExr(path);
    try {
        Imf::MultiPartInputFile file(path.c_str(), exrThreads());
        for (int part = 0; part < file.parts(); ++part) {
            const Imf::Header& header = file.header(part);
            if (isDeep(header)) continue;
            const std::optional<ChannelPick> pick = pickChannels(header.channels());
            if (!pick) continue;
            ImageRgb img;
            if (!pick->rgb() && pick->chroma) {
                if (part != 0)
                    throw Error(
                        path,
                        "luminance-chroma (Y, RY, BY) channels are supported only in a file's first part");
                img = readLuminanceChroma(path, pick->prefix);
            } else {
                img = readPart(path, file, part, *pick);
            }
            toRec709(img, chromaticitiesOf(header));
            requireFinite(img, path, "; environment maps must hold finite radiance");
            if (layout) *layout = layoutOf(header);
            return img;
        }
        const Imf::Header& first = file.header(0);
        if (isDeep(first)) throw Error(path, "is a deep EXR file; only flat images can be read");
        throw Error(path, "has no R, G, B or Y channels; it has: " + channelNames(first.channels()));
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {  // Iex::BaseExc, std::bad_alloc from corrupt sizes, …
        throw corrupt(path, e);
    }
}

void writeExr(const std::string& path, const ImageRgb& img, EnvmapLayout layout, ExrPixelType type,
              ExrCompression compression, const ExrStringAttributes& strings) {
    if (img.empty() || img.width <= 0 || img.height <= 0 ||
        img.pixels.size() != size_t(img.width) * size_t(img.height))
        throw Error(path, "cannot write an empty image");
    if (layout == EnvmapLayout::Cube && img.height != 6 * img.width)
        throw Error(path, "cannot write a cube map of " + std::to_string(img.width) + "×" +
                              std::to_string(img.height) +
                              " pixels: a cube map is W×6W (six square faces stacked vertically)");
    requireFinite(img, path, "; refusing to write it");

    Imf::Header header(img.width, img.height);
    header.compression() = toImf(compression);
    const Imf::PixelType pt = type == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(pt));
    if (layout != EnvmapLayout::None)
        Imf::addEnvmap(header, layout == EnvmapLayout::Cube ? Imf::ENVMAP_CUBE : Imf::ENVMAP_LATLONG);
    for (const auto& [name, value] : strings) header.insert(name, Imf::StringAttribute(value));

    Imf::FrameBuffer fb;
    const Imath::Box2i dw = header.dataWindow();
    std::vector<half> halves;
    if (type == ExrPixelType::Half) {
        // Clamp to half's range: an overflowing value would be stored as infinity.
        constexpr float kHalfMax = 65504.0f;
        halves.resize(img.pixels.size() * 3);
        for (size_t i = 0; i < img.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c)
                halves[3 * i + size_t(c)] = half(std::clamp(img.pixels[i][c], -kHalfMax, kHalfMax));
        const size_t xs = 3 * sizeof(half), ys = xs * size_t(img.width);
        for (int c = 0; c < 3; ++c)
            fb.insert(std::string(1, "RGB"[c]), Imf::Slice::Make(Imf::HALF, halves.data() + c, dw, xs, ys));
    } else {
        const char* base = reinterpret_cast<const char*>(img.pixels.data());
        const size_t xs = sizeof(Rgb), ys = xs * size_t(img.width);
        for (int c = 0; c < 3; ++c)
            fb.insert(std::string(1, "RGB"[c]),
                      Imf::Slice::Make(Imf::FLOAT, base + size_t(c) * sizeof(float), dw, xs, ys));
    }
    writeFileAtomically(path, [&](const std::string& temp) {
        try {
            Imf::OutputFile out(temp.c_str(), header, exrThreads());
            out.setFrameBuffer(fb);
            out.writePixels(img.height);
        } catch (const std::exception& e) {
            throw Error(path, std::string("cannot write EXR file (") + e.what() + ")");
        }
    });
}

ExrInfo probeExr(const std::string& path) {
    checkIsExr(path);
    try {
        Imf::MultiPartInputFile file(path.c_str(), exrThreads());
        const Imf::Header& h = file.header(0);
        ExrInfo info;
        const Imath::Box2i dw = h.dataWindow(), disp = h.displayWindow();
        info.width = dw.max.x - dw.min.x + 1, info.height = dw.max.y - dw.min.y + 1;
        info.dataX = dw.min.x, info.dataY = dw.min.y;
        info.displayWidth = disp.max.x - disp.min.x + 1, info.displayHeight = disp.max.y - disp.min.y + 1;
        info.parts = file.parts();
        info.tiled = h.hasTileDescription();
        info.deep = isDeep(h);
        const int comp = int(h.compression());
        info.compression =
            comp >= 0 && comp < int(std::size(kCompressionNames)) ? kCompressionNames[comp] : "unknown";
        for (auto it = h.channels().begin(); it != h.channels().end(); ++it)
            info.channels.push_back({it.name(), pixelTypeName(it.channel().type), it.channel().xSampling,
                                     it.channel().ySampling});
        info.layout = layoutOf(h);
        for (auto it = h.begin(); it != h.end(); ++it)
            if (const auto* sa = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
                info.strings[it.name()] = sa->value();
        const Chromaticities c = chromaticitiesOf(h);
        if (!c.isRec709()) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "r(%.4f,%.4f) g(%.4f,%.4f) b(%.4f,%.4f) w(%.4f,%.4f)", c.red.x,
                          c.red.y, c.green.x, c.green.y, c.blue.x, c.blue.y, c.white.x, c.white.y);
            info.primaries = buf;
        }
        return info;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw corrupt(path, e);
    }
}

}  // namespace envy
