#pragma once
/// \file Radiance RGBE (.hdr / .pic) input, written for envyLight (no third-party reader).
///
/// Format (Ward, "Real Pixels", Graphics Gems II, and Radiance's color.c / header.c):
///   "#?RADIANCE" (or any "#?" program id), header lines up to a blank line, a resolution line
///   such as "-Y 512 +X 1024", then scanlines of 4-byte RGBE pixels, each scanline flat,
///   old-style run-length encoded, or new-style (per-component) run-length encoded.
#include <string>

#include "core/image/image.h"

namespace envy {

/// What the header of a Radiance file says.
struct HdrInfo {
    int width = 0, height = 0;  ///< the image size readHdr() returns (X and Y extents)
    std::string resolution;     ///< the resolution line as written, e.g. "-Y 512 +X 1024"
    std::string format = "32-bit_rle_rgbe";
    double exposure = 1.0;  ///< product of the EXPOSURE lines (pixels are divided by it)
    double colorCorrection[3] = {1.0, 1.0, 1.0};  ///< product of the COLORCORR lines
    bool hasPrimaries = false;                    ///< a PRIMARIES line is present (then converted to Rec.709)
};

/// Reads a Radiance RGBE file as scene-linear Rec.709.
///
/// All eight orientations of the resolution line are supported; the result has (0,0) at the
/// top-left (Radiance's +Y is up, +X right). Pixel values are RGBE-decoded as Radiance does,
/// (m + 0.5)·2^(e−136), then divided by EXPOSURE and COLORCORR; a PRIMARIES line other than
/// Rec.709's is converted with Bradford adaptation. Files without PRIMARIES are taken to be
/// Rec.709, as every HDR tool does in practice.
///
/// \throws envy::Error(path, …): cannot open; "not a Radiance HDR file" (no "#?" magic);
///   "bad header line N: …" (unusable FORMAT, EXPOSURE, COLORCORR or PRIMARIES; XYZE data is
///   refused); "bad resolution line N: …"; "truncated scanline at row Y"; "corrupt scanline at
///   row Y: …". Rows are counted in file order (top to bottom for the usual "-Y H +X W").
ImageRgb readHdr(const std::string& path);

/// Reads only the header and resolution line. Throws as readHdr().
HdrInfo probeHdr(const std::string& path);

}  // namespace envy
