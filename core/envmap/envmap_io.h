#pragma once
/// \file Environment-map files: EXR (lat-long or cube) and Radiance .hdr in, EXR out.
#include <string>

#include "core/envmap/cubemap.h"
#include "core/envmap/latlong.h"
#include "core/image/exr_io.h"

namespace envy {

/// What was read, before any resampling.
struct EnvMapFile {
    CubeMap map;                                  ///< as a cube map at the requested face resolution
    EnvmapLayout layout = EnvmapLayout::LatLong;  ///< layout of the file
    int width = 0, height = 0;                    ///< file resolution
};

/// Reads \p path (.exr, .hdr or .pic). The layout comes from the EXR `envmap` attribute,
/// else from the aspect (2:1 lat-long, 1:6 cube); anything else is an error that says so.
/// \p faceRes 0 keeps the file's own resolution (a cube's face size; for lat-long the
/// power of two nearest below height/2).
EnvMapFile readEnvMap(const std::string& path, int faceRes = 0);
/// readEnvMap(path, faceRes).map
CubeMap loadEnvMap(const std::string& path, int faceRes = 0);

/// How writeEnvMap() stored a map's values.
struct EnvMapWritten {
    ExrPixelType type = ExrPixelType::Half;
    size_t valuesBeyondHalf = 0;  ///< values beyond half floats' ±65504 (they make it float)
    float peak = 0;               ///< the largest value written
    /// "" for half, else "3 values up to 200000 exceed half floats' 65504: written as 32-bit
    /// float" — the note the CLI and the Write node report.
    std::string note() const;
};

/// Writes an EXR with the `envmap` attribute: a cube (N×6N, OpenEXR face layout) or a
/// lat-long of \p latLongHeight rows (0: 2·faceRes). Atomic (temporary file + rename).
/// Values are stored as 16-bit half floats when every one fits (|v| ≤ 65504), else as 32-bit
/// floats: a real sun is above 65504, and clamping it lost a third of ∫L dω (issue 12).
EnvMapWritten writeEnvMap(const std::string& path, const CubeMap& map, EnvmapLayout layout, int latLongHeight = 0);

/// The OpenEXR cube-map image (N wide, 6N tall; faces flipped as Imf::CubeMap::pixelPosition).
ImageRgb cubeToImage(const CubeMap& map);
/// Inverse of cubeToImage; \p image must be N×6N.
CubeMap cubeFromImage(const ImageRgb& image);

}  // namespace envy
