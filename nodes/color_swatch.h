#pragma once
/// \file How the parameter panel shows a scene-linear colour as a swatch and takes a colour
/// back from a picker. Colour parameters (a tint, a fill colour) are linear and may exceed 1;
/// a picker works on display values in [0, 1]. The swatch shows the colour's hue at its
/// intensity: divided by its largest component when that exceeds 1 (the scale), encoded with
/// the sRGB transfer function; a picked colour is decoded and multiplied by the same scale,
/// so picking changes the hue and keeps an HDR tint's intensity.
#include <array>

#include <glm/vec3.hpp>

namespace envy::nodes {

/// The sRGB transfer function (IEC 61966-2-1) and its inverse, on [0, 1].
double srgbEncode(double linear);
double srgbDecode(double encoded);

/// The scale a colour is shown at: its largest component if above 1, else 1.
double swatchScale(const glm::dvec3& linear);

/// The 8-bit sRGB swatch of \p linear (negative components shown as 0).
std::array<int, 3> swatchOf(const glm::dvec3& linear);

/// The linear colour of an 8-bit picked colour \p rgb8 at \p scale (swatchScale of the colour
/// it replaces): swatchOf(colourFromPicked(swatchOf(c), swatchScale(c))) == swatchOf(c).
glm::dvec3 colourFromPicked(const std::array<int, 3>& rgb8, double scale);

}  // namespace envy::nodes
