#pragma once
/// \file The read interface to a scene's light transport, used by relighting (prt/),
/// selection and edits (edit/) and the exact renderer.
///
/// Pixel p (= y·width + x) of the rendered image has, for every texel j of the light
/// cube map (6·N² texels, N = lightFaceRes, texel order of envy::CubeMap), an RGB
/// transport value already integrated over the texel's solid angle (§3 notation):
///
///     T[p][j] = ∫_texel j ρ_x(ω → ω_o) V_x(ω) (ω·n_x) dω        (averaged over sub-pixels)
///
/// so the rendered pixel is B_p = Σ_j T[p][j] · L_j, per channel, with L the environment
/// map box-filtered to N (envy::downsample). Pixels that see the map directly carry
/// the view-direction texel with weight 1 (per sub-sample), so B = L(view).
#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/util/error.h"
#include "core/util/math.h"
#include "core/util/progress.h"

namespace envy {

/// What the centre sample of a pixel sees.
struct PixelSample {
    bool hit = false;       ///< false: the pixel sees the environment map
    Vec3 position{0};       ///< world-space hit point
    Vec3 normal{0};         ///< unit shading normal
    Vec3 viewDir{0};        ///< unit direction from the eye through the pixel
    uint32_t material = 0;
    float coverage = 0;     ///< fraction of sub-samples that hit the scene
};

/// Read access to a transport matrix. Implementations are thread-safe for reads.
class TransportSource {
public:
    virtual ~TransportSource() = default;

    virtual int width() const = 0;
    virtual int height() const = 0;
    virtual int lightFaceRes() const = 0;
    size_t pixelCount() const { return size_t(width()) * size_t(height()); }
    size_t texelCount() const { return 6 * size_t(lightFaceRes()) * size_t(lightFaceRes()); }

    /// Exact row of pixel \p p into \p out (texelCount() entries).
    virtual void readRow(uint32_t p, std::span<Rgb> out) const = 0;
    /// Rows in pixel order, in blocks: \p visit(firstPixel, count, rows) with rows holding
    /// count·texelCount() values, row-major. The whole matrix need not fit in memory.
    virtual void forEachBlock(const std::function<void(uint32_t, uint32_t, std::span<const Rgb>)>& visit,
                              ProgressFn progress = {}) const = 0;
    virtual const PixelSample& pixel(uint32_t p) const = 0;
    /// Identifies the content (scene + settings); equal keys mean equal matrices.
    virtual uint64_t key() const = 0;
};

/// A transport matrix held in memory: for tests and tiny scenes.
class InMemoryTransport final : public TransportSource {
public:
    InMemoryTransport(int width, int height, int lightFaceRes, uint64_t key = 0)
        : w_(width), h_(height), n_(lightFaceRes), key_(key),
          rows_(size_t(width) * size_t(height) * 6 * size_t(lightFaceRes) * size_t(lightFaceRes), Rgb(0)),
          pixels_(size_t(width) * size_t(height)) {}

    int width() const override { return w_; }
    int height() const override { return h_; }
    int lightFaceRes() const override { return n_; }
    uint64_t key() const override { return key_; }

    std::span<Rgb> row(uint32_t p) { return std::span<Rgb>(rows_).subspan(size_t(p) * texelCount(), texelCount()); }
    std::span<const Rgb> row(uint32_t p) const {
        return std::span<const Rgb>(rows_).subspan(size_t(p) * texelCount(), texelCount());
    }
    PixelSample& pixelMut(uint32_t p) { return pixels_[p]; }

    void readRow(uint32_t p, std::span<Rgb> out) const override {
        auto r = row(p);
        std::copy(r.begin(), r.end(), out.begin());
    }
    void forEachBlock(const std::function<void(uint32_t, uint32_t, std::span<const Rgb>)>& visit,
                      ProgressFn progress = {}) const override {
        const uint32_t block = 256;
        const uint32_t n = uint32_t(pixelCount());
        for (uint32_t first = 0; first < n; first += block) {
            uint32_t count = std::min(block, n - first);
            visit(first, count, std::span<const Rgb>(rows_).subspan(size_t(first) * texelCount(), size_t(count) * texelCount()));
            if (progress && !progress(double(first + count) / n)) throw Cancelled();
        }
    }
    const PixelSample& pixel(uint32_t p) const override { return pixels_[p]; }

private:
    int w_, h_, n_;
    uint64_t key_;
    std::vector<Rgb> rows_;
    std::vector<PixelSample> pixels_;
};

}  // namespace envy
