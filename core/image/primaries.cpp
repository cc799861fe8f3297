#include "core/image/primaries.h"

#include <cmath>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>

namespace envy {

namespace {

glm::dvec3 xyToXyz(const glm::dvec2& xy) { return {xy.x / xy.y, 1.0, (1.0 - xy.x - xy.y) / xy.y}; }

}  // namespace

bool Chromaticities::isRec709(double tol) const {
    const Chromaticities r = rec709();
    auto near = [tol](const glm::dvec2& a, const glm::dvec2& b) {
        return std::abs(a.x - b.x) <= tol && std::abs(a.y - b.y) <= tol;
    };
    return near(red, r.red) && near(green, r.green) && near(blue, r.blue) && near(white, r.white);
}

glm::dmat3 rgbToXyz(const Chromaticities& c) {
    // SMPTE RP 177: the primaries' XYZ (Y = 1) as columns, each scaled by S so that
    // M · (1,1,1) is the white point's XYZ.
    const glm::dmat3 p(xyToXyz(c.red), xyToXyz(c.green), xyToXyz(c.blue));
    const glm::dvec3 s = glm::inverse(p) * xyToXyz(c.white);
    return glm::dmat3(p[0] * s.x, p[1] * s.y, p[2] * s.z);
}

glm::dmat3 bradfordAdaptation(const glm::dvec2& from, const glm::dvec2& to) {
    // Bradford cone response matrix (Lam 1985), written row by row; glm is column-major, so
    // build its transpose and transpose back.
    const glm::dmat3 b = glm::transpose(glm::dmat3(0.8951, 0.2664, -0.1614,  //
                                                   -0.7502, 1.7135, 0.0367,  //
                                                   0.0389, -0.0685, 1.0296));
    const glm::dvec3 src = b * xyToXyz(from);
    const glm::dvec3 dst = b * xyToXyz(to);
    glm::dmat3 scale(1.0);
    for (int i = 0; i < 3; ++i) scale[i][i] = dst[i] / src[i];
    return glm::inverse(b) * scale * b;
}

glm::dmat3 rgbToRec709(const Chromaticities& c) {
    if (c.isRec709(0.0)) return glm::dmat3(1.0);
    const Chromaticities r = Chromaticities::rec709();
    return glm::inverse(rgbToXyz(r)) * bradfordAdaptation(c.white, r.white) * rgbToXyz(c);
}

}  // namespace envy
