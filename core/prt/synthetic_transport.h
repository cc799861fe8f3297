#pragma once
/// \file A procedural transport matrix, for benchmarks at the paper's settings (256² pixels,
/// 6×64² light) before — or without — a ray-traced precompute, and for tests.
///
/// The scene is analytic, so no ray tracing is needed: an orthographic camera looks down
/// at 30° onto a unit sphere resting on the floor y = −1. Every pixel sees a surface:
///
///   - sphere points: modified Phong (kd = (0.50, 0.35, 0.25), ks = 0.3, exponent 40), lit
///     only from above the horizon (the floor blocks every direction with ω·y < 0: a hard
///     edge across the lobe);
///   - floor points: a two-tone checker, kd = 0.45 / 0.25, ks = 0.08, exponent 12, with the
///     sphere's shadow: the cone of directions towards the sphere is zeroed (a sharp disc).
///
/// Rows are T[j] = ρ(ω_j → ω_o)·V(ω_j)·max(0, n·ω_j)·Ω_j with the exact texel solid angles
/// Ω_j, as TransportSource specifies (one sample per pixel). Rows are generated on demand:
/// the full 256²×6×64² RGB matrix (19 GB as float) is never held in memory.
#include <cstdint>
#include <vector>

#include "core/transport/transport_source.h"

namespace envy {

/// A procedurally generated transport (see the file comment for the scene).
class SyntheticTransport final : public TransportSource {
public:
    /// Throws envy::Error for non-positive sizes.
    SyntheticTransport(int width, int height, int lightFaceRes);

    int width() const override { return w_; }
    int height() const override { return h_; }
    int lightFaceRes() const override { return n_; }
    uint64_t key() const override { return key_; }
    void readRow(uint32_t p, std::span<Rgb> out) const override;
    /// Blocks of 64 rows generated in parallel (TBB).
    void forEachBlock(const std::function<void(uint32_t, uint32_t, std::span<const Rgb>)>& visit,
                      ProgressFn progress = {}) const override;
    const PixelSample& pixel(uint32_t p) const override { return pixels_[p]; }

private:
    int w_, h_, n_;
    uint64_t key_;
    Vec3 viewDir_;
    std::vector<PixelSample> pixels_;
};

}  // namespace envy
