#pragma once
/// \file PNG output of previews: scene-linear images through an OCIO display transform.
#include <cstdint>
#include <string>

#include "core/image/image.h"

namespace envy {

class DisplayTransform;

/// Writes \p linear through \p display as an 8-bit RGB PNG, atomically (temporary file in the
/// same directory, then rename()). Parent directories are not created.
/// \throws envy::Error(path, …) if the image is empty or the file cannot be written.
void writePng(const std::string& path, const ImageRgb& linear, const DisplayTransform& display);

/// Writes already display-encoded 8-bit RGB (3·width·height bytes, row-major, top row first)
/// as a PNG, atomically. \throws envy::Error(path, …) as writePng().
void writePng8(const std::string& path, int width, int height, const uint8_t* rgb);

}  // namespace envy
