#pragma once
/// \file RGB primaries and white points: the matrices that bring a file's RGB into envyLight's
/// working space, scene-linear Rec.709 (sRGB primaries, D65 white).
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>

namespace envy {

/// CIE 1931 xy chromaticities of an RGB space's three primaries and its white point
/// (the content of OpenEXR's `chromaticities` attribute).
struct Chromaticities {
    glm::dvec2 red{0.6400, 0.3300};
    glm::dvec2 green{0.3000, 0.6000};
    glm::dvec2 blue{0.1500, 0.0600};
    glm::dvec2 white{0.3127, 0.3290};  ///< D65

    /// Rec.709 / sRGB primaries, D65 white: envyLight's working space and OpenEXR's default.
    static Chromaticities rec709() { return {}; }
    /// True when every coordinate is within \p tol of Rec.709's (files rounded to 4 digits count).
    bool isRec709(double tol = 1e-4) const;
};

/// RGB → CIE XYZ for \p c (columns are the primaries' XYZ, scaled so RGB (1,1,1) gives the white
/// point with Y = 1). Column-vector convention: xyz = M · rgb.
glm::dmat3 rgbToXyz(const Chromaticities& c);

/// Von Kries adaptation in the Bradford cone space taking XYZ under white \p from to XYZ under
/// white \p to (the adaptation OCIO's "_BFD" built-ins and ACES use).
glm::dmat3 bradfordAdaptation(const glm::dvec2& from, const glm::dvec2& to);

/// RGB in space \p c → scene-linear Rec.709, adapting the white point to D65 (Bradford).
/// The identity when \p c is Rec.709.
glm::dmat3 rgbToRec709(const Chromaticities& c);

}  // namespace envy
