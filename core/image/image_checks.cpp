#include "core/image/image_checks.h"

#include <algorithm>
#include <cmath>

#include "core/util/error.h"

namespace envy {

std::optional<std::string> describeNonFinite(const ImageRgb& img) {
    size_t count = 0;
    size_t first = 0;
    bool firstIsNan = false;
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        const Rgb& p = img.pixels[i];
        if (std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b)) continue;
        if (count++ == 0) {
            first = i;
            firstIsNan = std::isnan(p.r) || std::isnan(p.g) || std::isnan(p.b);
        }
    }
    if (count == 0) return std::nullopt;
    const size_t w = size_t(std::max(img.width, 1));
    return "pixel (" + std::to_string(first % w) + ", " + std::to_string(first / w) + ") is " +
           (firstIsNan ? "NaN" : "infinite") + " (" + std::to_string(count) +
           (count == 1 ? " pixel is" : " pixels are") + " NaN or infinite)";
}

void requireFinite(const ImageRgb& img, const std::string& where, const std::string& advice) {
    if (auto msg = describeNonFinite(img)) throw Error(where, *msg + advice);
}

}  // namespace envy
