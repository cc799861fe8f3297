#pragma once
/// \file Reading an HDR image whatever its format.
#include <string>

#include "core/image/image.h"

namespace envy {

/// Reads an OpenEXR or Radiance .hdr file, chosen by the file's magic bytes (not its name;
/// the name only picks whose error message a file with neither signature gets).
/// \p layout receives the EXR `envmap` attribute's layout; None for .hdr files.
/// \throws envy::Error(path, …) as readExr() / readHdr(), or if the format is neither.
ImageRgb readImage(const std::string& path, EnvmapLayout* layout = nullptr);

}  // namespace envy
