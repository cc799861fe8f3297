#include "core/envmap/envmap_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <string>

#include "core/envmap/convert.h"
#include "core/image/exr_io.h"
#include "core/image/image_io.h"
#include "core/util/error.h"

namespace envy {

namespace {

/// Column and row (within the face's block) of texel (i, j): Imf::CubeMap::pixelPosition
/// with positionInFace = (i, j).
void filePosition(Face f, int n, int i, int j, int* col, int* row) {
    switch (f) {
        case Face::PosX: *col = j; *row = n - 1 - i; break;
        case Face::NegX: *col = n - 1 - j; *row = n - 1 - i; break;
        case Face::PosY: *col = i; *row = n - 1 - j; break;
        case Face::NegY: *col = i; *row = j; break;
        case Face::PosZ: *col = n - 1 - i; *row = n - 1 - j; break;
        default: *col = i; *row = n - 1 - j; break;
    }
}

int powerOfTwoAtMost(int v) {
    int p = 1;
    while (p * 2 <= v) p *= 2;
    return p;
}

}  // namespace

ImageRgb cubeToImage(const CubeMap& map) {
    const int n = map.faceRes();
    ImageRgb img(n, 6 * n);
    for (int f = 0; f < kFaceCount; ++f)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                int col, row;
                filePosition(Face(f), n, i, j, &col, &row);
                img.at(col, f * n + row) = map.at(Face(f), i, j);
            }
    return img;
}

CubeMap cubeFromImage(const ImageRgb& img) {
    const int n = img.width;
    if (n <= 0 || img.height != 6 * n)
        throw Error("a cube map image must be N wide and 6N tall, got " + std::to_string(img.width) + "×" +
                    std::to_string(img.height));
    CubeMap map(n);
    for (int f = 0; f < kFaceCount; ++f)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                int col, row;
                filePosition(Face(f), n, i, j, &col, &row);
                map.at(Face(f), i, j) = img.at(col, f * n + row);
            }
    return map;
}

EnvMapFile readEnvMap(const std::string& path, int faceRes) {
    // By content, not by name: a map saved as .exr by a tool that wrote Radiance, or
    // renamed, still reads (core/image/image_io.h).
    EnvmapLayout layout = EnvmapLayout::None;
    const ImageRgb img = readImage(path, &layout);
    EnvMapFile out;
    out.width = img.width;
    out.height = img.height;
    if (layout == EnvmapLayout::None) {
        if (img.width == 2 * img.height)
            layout = EnvmapLayout::LatLong;
        else if (img.height == 6 * img.width)
            layout = EnvmapLayout::Cube;
        else
            throw Error(path, "image is " + std::to_string(img.width) + "×" + std::to_string(img.height) +
                                  " and has no envmap attribute: neither 2:1 (lat-long) nor 1:6 (cube). It's "
                                  "unlikely this is an environment map");
    }
    if (layout == EnvmapLayout::LatLong && img.width != 2 * img.height)
        throw Error(path, "envmap attribute says lat-long but the image is " + std::to_string(img.width) + "×" +
                              std::to_string(img.height) + ", not 2:1");
    if (layout == EnvmapLayout::Cube && img.height != 6 * img.width)
        throw Error(path, "envmap attribute says cube but the image is " + std::to_string(img.width) + "×" +
                              std::to_string(img.height) + ", not N×6N");
    out.layout = layout;
    try {
        if (layout == EnvmapLayout::LatLong) {
            const int n = faceRes > 0 ? faceRes : std::max(1, powerOfTwoAtMost(img.height / 2));
            out.map = latLongToCube(LatLongMap(std::move(img)), n);
        } else {
            CubeMap cube = cubeFromImage(img);
            out.map = faceRes > 0 ? resample(cube, faceRes) : std::move(cube);
        }
    } catch (const Error& e) {
        throw Error(path, e.what());
    }
    return out;
}

CubeMap loadEnvMap(const std::string& path, int faceRes) { return readEnvMap(path, faceRes).map; }

std::string EnvMapWritten::note() const {
    if (type == ExrPixelType::Half) return "";
    std::ostringstream s;
    s << valuesBeyondHalf << (valuesBeyondHalf == 1 ? " value" : " values") << " up to " << peak
      << " exceed half floats' 65504: written as 32-bit float";
    return s.str();
}

EnvMapWritten writeEnvMap(const std::string& path, const CubeMap& map, EnvmapLayout layout, int latLongHeight) {
    const ImageRgb image =
        layout == EnvmapLayout::Cube ? cubeToImage(map) : cubeToLatLong(map, latLongHeight).image();
    // Half floats hold ±65504 (and ~3 significant digits, well within the 0.5% of ∫L dω the
    // conversions keep); beyond, only float keeps the value.
    constexpr float kHalfMax = 65504.0f;
    EnvMapWritten w;
    for (const Rgb& p : image.pixels)
        for (int c = 0; c < 3; ++c) {
            const float v = std::abs(p[c]);
            w.peak = std::max(w.peak, v);
            if (v > kHalfMax) ++w.valuesBeyondHalf;
        }
    w.type = w.valuesBeyondHalf > 0 ? ExrPixelType::Float : ExrPixelType::Half;
    writeExr(path, image, layout == EnvmapLayout::Cube ? EnvmapLayout::Cube : EnvmapLayout::LatLong, w.type);
    return w;
}

}  // namespace envy
