#include "core/transport/pixel_lighting.h"

#include <algorithm>
#include <string>

#include "core/util/error.h"

namespace envy {

PixelLighting pixelLighting(const TransportSource& transport, const CubeMap& light, uint32_t pixel, int count) {
    if (pixel >= transport.pixelCount())
        throw Error("pixel lighting", "pixel " + std::to_string(pixel) + " is outside the " +
                                          std::to_string(transport.width()) + "×" + std::to_string(transport.height()) +
                                          " image");
    if (light.faceRes() != transport.lightFaceRes())
        throw Error("pixel lighting", "the light is at face resolution " + std::to_string(light.faceRes()) +
                                          ", the transport at " + std::to_string(transport.lightFaceRes()));
    std::vector<Rgb> row(transport.texelCount());
    transport.readRow(pixel, row);
    PixelLighting out;
    out.pixel = pixel;
    std::vector<TexelShare> all;
    glm::dvec3 sum(0);
    for (size_t j = 0; j < row.size(); ++j) {
        const Rgb c = row[j] * light[j];  // §3: B_x = Σ_ω L(ω) t_x(ω), one term
        sum += glm::dvec3(c);
        if (luminance(c) > 0) all.push_back({uint32_t(j), light.direction(j), c, luminance(c)});
    }
    out.value = Rgb(sum);
    out.litTexels = all.size();
    const float total = luminance(out.value);
    const size_t k = std::min(all.size(), size_t(std::max(count, 0)));
    std::partial_sort(all.begin(), all.begin() + std::ptrdiff_t(k), all.end(), [](const TexelShare& a, const TexelShare& b) {
        return a.share != b.share ? a.share > b.share : a.texel < b.texel;
    });
    all.resize(k);
    for (TexelShare& t : all) {
        t.share = total > 0 ? t.share / total : 0.0f;
        out.topShare += t.share;
    }
    out.top = std::move(all);
    return out;
}

}  // namespace envy
