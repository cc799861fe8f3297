#pragma once
/// \file The image of a precompute in progress: B_p = Σ_j T[p][j]·L_j (§3) of every pixel
/// whose row is done, exactly, and for the others the value of the nearest done pixel of
/// the coarse-to-fine grids (precompute.h, PixelOrder::CoarseToFine) — so after 1/64 of the
/// precompute the whole image shows at 1/8 resolution, sharpening as the levels complete,
/// and when it is complete the image is the exact render.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/image/image.h"

namespace envy {

class ProgressiveRender {
public:
    /// An image of \p width × \p height lit by \p light (at the transport's light
    /// resolution: lightForTransport()).
    ProgressiveRender(int width, int height, CubeMap light);

    /// Adds the finished rows of \p pixels (a RowBlockSink's arguments). Thread-safe.
    void add(std::span<const uint32_t> pixels, std::span<const Rgb> rows);
    /// Fraction of the pixels done.
    double fraction() const;
    /// The image so far (black where no pixel of any grid level is done yet). Thread-safe.
    ImageRgb image() const;

private:
    int w_, h_;
    CubeMap light_;
    mutable std::mutex mu_;
    std::vector<Rgb> values_;
    std::vector<uint8_t> done_;
    size_t doneCount_ = 0;
};

}  // namespace envy
