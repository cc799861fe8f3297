#include "core/transport/progressive_render.h"

#include "core/transport/precompute.h"
#include "core/util/error.h"

namespace envy {

ProgressiveRender::ProgressiveRender(int width, int height, CubeMap light)
    : w_(width), h_(height), light_(std::move(light)), values_(size_t(width) * size_t(height)),
      done_(size_t(width) * size_t(height), 0) {}

void ProgressiveRender::add(std::span<const uint32_t> pixels, std::span<const Rgb> rows) {
    const size_t texels = light_.texelCount();
    if (rows.size() != pixels.size() * texels)
        throw Error("ProgressiveRender", "rows of " + std::to_string(rows.size() / std::max<size_t>(1, pixels.size())) +
                                             " texels for a light of " + std::to_string(texels));
    const std::span<const Rgb> l = light_.texels();
    std::vector<Rgb> b(pixels.size(), Rgb(0));
    for (size_t q = 0; q < pixels.size(); ++q) {
        const Rgb* row = rows.data() + q * texels;
        Rgb acc(0);
        for (size_t j = 0; j < texels; ++j) acc += row[j] * l[j];
        b[q] = acc;
    }
    std::lock_guard lock(mu_);
    for (size_t q = 0; q < pixels.size(); ++q) {
        const uint32_t p = pixels[q];
        if (p >= values_.size()) continue;
        values_[p] = b[q];
        if (!done_[p]) ++doneCount_;
        done_[p] = 1;
    }
}

double ProgressiveRender::fraction() const {
    std::lock_guard lock(mu_);
    return values_.empty() ? 1.0 : double(doneCount_) / double(values_.size());
}

ImageRgb ProgressiveRender::image() const {
    ImageRgb out(w_, h_);
    std::lock_guard lock(mu_);
    for (int y = 0; y < h_; ++y)
        for (int x = 0; x < w_; ++x) {
            const size_t p = size_t(y) * size_t(w_) + size_t(x);
            if (done_[p]) {
                out.pixels[p] = values_[p];
                continue;
            }
            // The pixel's anchor on the finest grid (step 2, 4, 8) that has it done.
            for (int step = 2; step <= kCoarsestStep; step *= 2) {
                const size_t a = size_t(y - y % step) * size_t(w_) + size_t(x - x % step);
                if (done_[a]) {
                    out.pixels[p] = values_[a];
                    break;
                }
            }
        }
    return out;
}

}  // namespace envy
