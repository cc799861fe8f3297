#pragma once
/// \file Real-time relighting with the compressed transport (Ng et al. 2003; paper §4 "Rendering").
///
/// Per frame: box-filter the environment map to the light resolution (envy::resample), Haar
/// transform it (WaveletLight), then for every pixel the sparse dot product
/// B_p = Σ_k T̃_p[k]·L̃[k] over its kept terms (the wavelet transform is orthonormal, so this
/// equals Σ_j T_p[j]·L_j up to the dropped terms). The multiply runs on all TBB threads
/// and, where the CPU has them, with AVX-512 or AVX2+F16C kernels; the scalar kernel is the
/// portable reference.
///
/// Rendering is linear in the light, so layers (e.g. the foreground and background of a
/// selection, §3) are relit in one pass over the transport — it is read once, whatever
/// the layer count — and re-composed as Σ w_i·B_i in O(pixels) (LayeredImage).
#include <span>
#include <string>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/image/image.h"
#include "core/prt/compressed_transport.h"

namespace envy {

/// The Haar-transformed light, as the kernels read it: interleaved R, G, B, 0 (16 bytes per
/// coefficient, one load per term for the shared-index kernels) and planar R, G, B (for
/// the per-channel gathers).
class WaveletLight {
public:
    WaveletLight() = default;
    /// Transforms \p light (its face resolution must be a power of two). \p keepTerms > 0
    /// keeps only that many largest coefficients (by max(|r|,|g|,|b|), area-weighted if
    /// asked) besides the six always-kept face scaling coefficients, as Ng et al. do.
    explicit WaveletLight(const CubeMap& light, int keepTerms = 0,
                          TermSelection selection = TermSelection::Magnitude);

    int faceRes() const { return n_; }
    size_t size() const { return planar_[0].size(); }
    Rgb coefficient(size_t k) const { return Rgb(planar_[0][k], planar_[1][k], planar_[2][k]); }
    /// 4 floats per coefficient (r, g, b, 0).
    const float* rgba() const { return rgba_.data(); }
    /// Channel \p c of every coefficient.
    const float* channel(int c) const { return planar_[size_t(c)].data(); }
    /// Non-zero coefficients (after any truncation).
    size_t nonZeroCount() const;

private:
    int n_ = 0;
    std::vector<float> rgba_;
    std::vector<float> planar_[3];
};

/// Box-filters / resamples \p env to \p lightFaceRes (envy::resample) and transforms it.
WaveletLight prepareLight(const CubeMap& env, int lightFaceRes, int keepTerms = 0,
                          TermSelection selection = TermSelection::Magnitude);

/// Sparse-multiply implementations.
enum class Kernel { Auto, Scalar, Avx2, Avx512 };
/// True when this CPU (and this build) can run \p k; Auto and Scalar always can.
bool kernelAvailable(Kernel k);
/// Auto → the fastest available (Avx512, else Avx2, else Scalar); others unchanged.
Kernel resolveKernel(Kernel k);
const char* toString(Kernel k);

/// Σ_i weights[i]·images[i] per channel (images of one size). Throws envy::Error on a
/// weight count mismatch or an empty list.
ImageRgb composeImages(std::span<const ImageRgb* const> images, std::span<const Rgb> weights);

/// Per-layer output images, re-composable without another multiply.
class LayeredImage {
public:
    LayeredImage() = default;
    LayeredImage(int width, int height, size_t layers, std::vector<std::string> names = {});

    int width() const { return width_; }
    int height() const { return height_; }
    size_t layerCount() const { return layers_.size(); }
    ImageRgb& layer(size_t i) { return layers_[i]; }
    const ImageRgb& layer(size_t i) const { return layers_[i]; }
    /// Name given at construction ("" if none).
    const std::string& name(size_t i) const { return names_[i]; }
    /// Index of the layer called \p name; throws envy::Error if there is none.
    size_t indexOf(const std::string& name) const;

    /// Σ_i weights[i]·B_i per channel (e.g. a tint on the foreground): linear, so it equals
    /// relighting Σ_i weights[i]·L_i. Throws envy::Error on a weight count mismatch.
    ImageRgb compose(std::span<const Rgb> weights) const;
    ImageRgb compose(std::span<const float> weights) const;
    /// Σ_i B_i: the render of the summed map.
    ImageRgb sum() const;

private:
    int width_ = 0, height_ = 0;
    std::vector<ImageRgb> layers_;
    std::vector<std::string> names_;
};

/// B for each light into \p out (one ImageRgb per light, resized as needed), in one pass over
/// the transport. Lights must match the transport's light resolution (envy::Error if not).
void relightInto(const CompressedTransport& transport, std::span<const WaveletLight* const> lights,
                 std::span<ImageRgb> out, Kernel kernel = Kernel::Auto);
/// The image lit by \p light.
ImageRgb relight(const CompressedTransport& transport, const WaveletLight& light,
                 Kernel kernel = Kernel::Auto);
/// The image lit by env map \p env (any resolution: resampled to the light resolution first).
ImageRgb relight(const CompressedTransport& transport, const CubeMap& env, Kernel kernel = Kernel::Auto);
/// One image per layer map (e.g. {Lf, Lb}), sharing one pass over the transport.
LayeredImage relightLayers(const CompressedTransport& transport, std::span<const CubeMap> layers,
                           std::vector<std::string> names = {}, Kernel kernel = Kernel::Auto);

}  // namespace envy
