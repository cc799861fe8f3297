#pragma once
/// \file OpenEXR input and output for environment maps and rendered images.
///
/// Files are read into scene-linear Rec.709 (a `chromaticities` attribute naming other
/// primaries is honoured), and written with OpenEXR's `envmap` attribute so that other tools
/// read lat-long and cube maps the way envyLight does (DESIGN.md, "Conventions").
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/image/image.h"

namespace envy {

/// Per-channel storage written by writeExr().
enum class ExrPixelType {
    Half,   ///< 16-bit float: ±65504, ~3 significant digits; values beyond are clamped on write
    Float,  ///< 32-bit float
};

/// OpenEXR compression methods (the values of Imf::Compression, by name).
enum class ExrCompression { None, Rle, Zips, Zip, Piz, Pxr24, B44, B44a, Dwaa, Dwab };

/// The name OpenEXR's tools use for \p c ("none", "rle", "zips", "zip", "piz", "pxr24", "b44",
/// "b44a", "dwaa", "dwab").
const char* exrCompressionName(ExrCompression c);
/// Inverse of exrCompressionName(), case-insensitive; std::nullopt for an unknown name.
std::optional<ExrCompression> parseExrCompression(const std::string& name);

/// One channel of an EXR file as probeExr() reports it.
struct ExrChannelInfo {
    std::string name;  ///< full name, layer prefix included ("diffuse.R")
    std::string type;  ///< "half", "float" or "uint"
    int xSampling = 1;
    int ySampling = 1;
};

/// What `envylight info` prints about an EXR file: its first part's header.
struct ExrInfo {
    int width = 0, height = 0;  ///< data-window size: the size readExr() returns
    int dataX = 0, dataY = 0;   ///< data-window origin (often, not always, 0,0)
    int displayWidth = 0, displayHeight = 0;
    int parts = 1;  ///< number of parts (multi-part files)
    bool tiled = false;
    bool deep = false;
    std::string compression;  ///< exrCompressionName() of the header's compression, or "unknown"
    std::vector<ExrChannelInfo> channels;
    /// Layout from the `envmap` attribute; None when the file has none (the env-map module
    /// then guesses from the aspect ratio).
    EnvmapLayout layout = EnvmapLayout::None;
    /// "Rec.709" when the file has no `chromaticities` attribute or names Rec.709's, otherwise
    /// "r(x,y) g(x,y) b(x,y) w(x,y)".
    std::string primaries = "Rec.709";
    /// The header's string attributes by name (`owner`, `envylight_generation`, …).
    std::map<std::string, std::string> strings;
};

/// String attributes writeExr() adds to the header (name → value).
using ExrStringAttributes = std::map<std::string, std::string>;

/// Reads the RGB image of an EXR file, scanline or tiled, any compression, half/float/uint
/// channels, as scene-linear Rec.709 floats.
///
/// Channel choice: R, G, B (a missing one of the three reads as 0); else Y alone (luminance,
/// copied to all three) or Y/RY/BY luminance-chroma; else the first layer, in name order, that
/// has `<layer>.R/G/B` (or `.Y`). A multi-part file's first part with such channels is read.
/// The returned image covers the data window (its origin may be anywhere); display-window
/// padding is not added. Primaries named by a `chromaticities` attribute are converted to
/// Rec.709 with Bradford adaptation.
///
/// \param layout if not null, receives the `envmap` attribute's layout, or None.
/// \throws envy::Error(path, …) if the file cannot be opened, is not an OpenEXR file, is deep,
///   truncated or corrupt, has no R, G, B or Y channels (the message lists the ones it has), or
///   holds NaN or infinite values ("pixel (x, y) is NaN", with the count of such pixels).
ImageRgb readExr(const std::string& path, EnvmapLayout* layout = nullptr);

/// Writes \p img as an RGB EXR file: scanlines, \p compression, \p type channels, and the
/// `envmap` attribute when \p layout is LatLong or Cube. Written atomically (a temporary file in
/// the same directory, then rename()), so a reader never sees a partial file. Parent directories
/// are not created. With ExrPixelType::Half, values beyond ±65504 are clamped so that they stay
/// finite (a half overflow would be infinite, which readExr() rejects).
///
/// \throws envy::Error(path, …) if the image is empty or holds NaN/infinite values, a cube map is
///   not W×6W, or the file cannot be written.
void writeExr(const std::string& path, const ImageRgb& img, EnvmapLayout layout,
              ExrPixelType type = ExrPixelType::Half, ExrCompression compression = ExrCompression::Zip,
              const ExrStringAttributes& strings = {});

/// Reads only the header of an EXR file (cheap: no pixels are decoded).
/// \throws envy::Error as readExr() for unreadable, non-EXR or corrupt files.
ExrInfo probeExr(const std::string& path);

}  // namespace envy
