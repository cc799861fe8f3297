#include "core/transport/background.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "core/transport/render_exact.h"
#include "core/util/error.h"

namespace envy {

void drawSharpBackground(ImageRgb& image, const TransportSource& transport, const Camera& camera, const CubeMap& env) {
    if (image.width != transport.width() || image.height != transport.height())
        throw Error("background: image and transport sizes differ");
    const CubeMap light = lightForTransport(env, transport.lightFaceRes());
    // Which sub-samples of an edge pixel missed is not stored (only the coverage), so a
    // fully-missed pixel is redrawn as a box filter over its area and an edge pixel swaps
    // its missed fraction's coarse texel for the fine lookup along the centre direction.
    tbb::parallel_for(0, image.height, [&](int y) {
        for (int x = 0; x < image.width; ++x) {
            const uint32_t p = uint32_t(y) * uint32_t(image.width) + uint32_t(x);
            const PixelSample& ps = transport.pixel(p);
            if (ps.coverage >= 1.0f) continue;
            if (ps.coverage <= 0.0f) {
                const int k = 3;  // 3×3 stratified lookups: a box filter over the pixel
                Rgb sum(0);
                for (int v = 0; v < k; ++v)
                    for (int u = 0; u < k; ++u)
                        sum += env.sampleBilinear(camera.rayDirection(x + (u + 0.5f) / k, y + (v + 0.5f) / k));
                image.at(x, y) = sum / float(k * k);
            } else {
                const Vec3 d = ps.viewDir;
                image.at(x, y) += (1.0f - ps.coverage) * (env.sampleBilinear(d) - light.sampleNearest(d));
            }
        }
    });
}

}  // namespace envy
