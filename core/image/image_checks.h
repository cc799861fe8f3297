#pragma once
/// \file Validation shared by the image readers and writers.
#include <optional>
#include <string>

#include "core/image/image.h"

namespace envy {

/// std::nullopt when every channel of every pixel is finite; otherwise a message naming the
/// first offending pixel in row-major order and how many there are, e.g.
/// "pixel (3, 1) is NaN (2 pixels are NaN or infinite)". Infinity reads "is infinite".
std::optional<std::string> describeNonFinite(const ImageRgb& img);

/// Throws envy::Error(\p where, describeNonFinite() + \p advice) when \p img is not finite.
void requireFinite(const ImageRgb& img, const std::string& where, const std::string& advice = std::string());

}  // namespace envy
