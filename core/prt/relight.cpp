#include "core/prt/relight.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/envmap/convert.h"
#include "core/prt/haar.h"
#include "core/prt/relight_kernels.h"
#include "core/util/error.h"

namespace envy {

WaveletLight::WaveletLight(const CubeMap& light, int keepTerms, TermSelection selection)
    : n_(light.faceRes()) {
    std::vector<Rgb> w(light.texels().begin(), light.texels().end());
    haar::forwardCube(std::span<Rgb>(w), n_);
    const size_t face = size_t(n_) * size_t(n_);
    if (keepTerms > 0 && size_t(keepTerms) + 6 < w.size()) {
        // Ng et al. §4: non-linear approximation of the light, the largest coefficients only
        // (the six face averages always stay, so a constant map is still exact).
        std::vector<float> imp(w.size());
        for (size_t k = 0; k < w.size(); ++k) {
            float v = std::max({std::abs(w[k].r), std::abs(w[k].g), std::abs(w[k].b)});
            if (selection == TermSelection::AreaWeighted) {
                const float side =
                    float(haar::supportSide(int(k % face % size_t(n_)), int(k % face / size_t(n_)), n_));
                v *= side * side;
            }
            imp[k] = haar::isScaling(uint32_t(k), n_) ? 0 : v;
        }
        std::vector<float> sorted = imp;
        std::nth_element(sorted.begin(), sorted.begin() + (keepTerms - 1), sorted.end(),
                         std::greater<float>());
        const float t = sorted[size_t(keepTerms - 1)];
        size_t ties =
            size_t(keepTerms) - size_t(std::count_if(imp.begin(), imp.end(), [&](float v) { return v > t; }));
        for (size_t k = 0; k < w.size(); ++k) {
            if (haar::isScaling(uint32_t(k), n_)) continue;
            const bool keep = imp[k] > t || (imp[k] == t && t > 0 && ties > 0 && ties--);
            if (!keep) w[k] = Rgb(0);
        }
    }
    rgba_.assign(4 * w.size(), 0.0f);
    for (int c = 0; c < 3; ++c) planar_[c].resize(w.size());
    for (size_t k = 0; k < w.size(); ++k)
        for (int c = 0; c < 3; ++c) rgba_[4 * k + size_t(c)] = planar_[c][k] = w[k][c];
}

size_t WaveletLight::nonZeroCount() const {
    size_t n = 0;
    for (size_t k = 0; k < size(); ++k) n += coefficient(k) != Rgb(0);
    return n;
}

WaveletLight prepareLight(const CubeMap& env, int lightFaceRes, int keepTerms, TermSelection selection) {
    if (env.faceRes() == lightFaceRes) return WaveletLight(env, keepTerms, selection);
    return WaveletLight(resample(env, lightFaceRes), keepTerms, selection);
}

bool kernelAvailable(Kernel k) {
    switch (k) {
        case Kernel::Avx512:
            return prt_detail::cpuHasAvx512();
        case Kernel::Avx2:
            return prt_detail::cpuHasAvx2();
        default:
            return true;
    }
}

Kernel resolveKernel(Kernel k) {
    if (k != Kernel::Auto) return k;
    if (prt_detail::cpuHasAvx512()) return Kernel::Avx512;
    if (prt_detail::cpuHasAvx2()) return Kernel::Avx2;
    return Kernel::Scalar;
}

const char* toString(Kernel k) {
    switch (k) {
        case Kernel::Auto:
            return "auto";
        case Kernel::Scalar:
            return "scalar";
        case Kernel::Avx2:
            return "avx2";
        case Kernel::Avx512:
            return "avx512";
    }
    return "?";
}

// ---- LayeredImage ------------------------------------------------------------------------

LayeredImage::LayeredImage(int width, int height, size_t layers, std::vector<std::string> names)
    : width_(width), height_(height), layers_(layers, ImageRgb(width, height)), names_(std::move(names)) {
    if (!names_.empty() && names_.size() != layers)
        throw Error("prt", "LayeredImage: " + std::to_string(names_.size()) + " names for " +
                               std::to_string(layers) + " layers");
    names_.resize(layers);
}

size_t LayeredImage::indexOf(const std::string& name) const {
    for (size_t i = 0; i < names_.size(); ++i)
        if (names_[i] == name) return i;
    throw Error("prt", "LayeredImage has no layer named '" + name + "'");
}

ImageRgb composeImages(std::span<const ImageRgb* const> images, std::span<const Rgb> weights) {
    if (images.empty() || weights.size() != images.size())
        throw Error("prt", "compose: " + std::to_string(weights.size()) + " weights for " +
                               std::to_string(images.size()) + " layers");
    ImageRgb out(images[0]->width, images[0]->height);
    for (size_t i = 0; i < images.size(); ++i) {
        const Rgb w = weights[i];
        const auto& src = images[i]->pixels;
        for (size_t p = 0; p < src.size(); ++p) out.pixels[p] += w * src[p];
    }
    return out;
}

ImageRgb LayeredImage::compose(std::span<const Rgb> weights) const {
    if (weights.size() != layers_.size())
        throw Error("prt", "LayeredImage::compose: " + std::to_string(weights.size()) + " weights for " +
                               std::to_string(layers_.size()) + " layers");
    if (layers_.empty()) return ImageRgb(width_, height_);
    std::vector<const ImageRgb*> images;
    for (const ImageRgb& l : layers_) images.push_back(&l);
    return composeImages(images, weights);
}

ImageRgb LayeredImage::compose(std::span<const float> weights) const {
    std::vector<Rgb> w(weights.begin(), weights.end());
    return compose(std::span<const Rgb>(w));
}

ImageRgb LayeredImage::sum() const { return compose(std::vector<Rgb>(layers_.size(), Rgb(1))); }

// ---- Relighting ---------------------------------------------------------------------------

void relightInto(const CompressedTransport& transport, std::span<const WaveletLight* const> lights,
                 std::span<ImageRgb> out, Kernel kernel) {
    if (out.size() != lights.size())
        throw Error("prt", "relight: " + std::to_string(out.size()) + " outputs for " +
                               std::to_string(lights.size()) + " lights");
    const Kernel k = resolveKernel(kernel);
    if (!kernelAvailable(k))
        throw Error("prt", std::string("relight: kernel ") + toString(k) + " is not available on this CPU");
    for (const WaveletLight* l : lights)
        if (!l || l->faceRes() != transport.lightFaceRes())
            throw Error("prt", "relight: light has face resolution " + std::to_string(l ? l->faceRes() : 0) +
                                   ", the transport " + std::to_string(transport.lightFaceRes()));
    for (ImageRgb& img : out)
        if (img.width != transport.width() || img.height != transport.height())
            img = ImageRgb(transport.width(), transport.height());
    const size_t pixels = transport.pixelCount();
    // Up to kMaxLayers lights share each pass: the terms are read from memory once for all.
    for (size_t first = 0; first < lights.size(); first += prt_detail::kMaxLayers) {
        prt_detail::KernelArgs args;
        args.transport = &transport;
        args.layers = std::min(prt_detail::kMaxLayers, lights.size() - first);
        for (size_t l = 0; l < args.layers; ++l) {
            args.lights[l] = lights[first + l];
            args.out[l] = out[first + l].pixels.data();
        }
        std::vector<float> pairs;
        if (prt_detail::usesPairTable(k, transport, args.layers)) {
            pairs = prt_detail::pairTable(*args.lights[0], *args.lights[1]);
            args.pairs = pairs.data();
        }
        tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels, 64),
                          [&](const tbb::blocked_range<size_t>& r) {
                              prt_detail::relightRange(k, args, r.begin(), r.end());
                          });
    }
}

ImageRgb relight(const CompressedTransport& transport, const WaveletLight& light, Kernel kernel) {
    const WaveletLight* l = &light;
    ImageRgb out;
    relightInto(transport, std::span<const WaveletLight* const>(&l, 1), std::span<ImageRgb>(&out, 1), kernel);
    return out;
}

ImageRgb relight(const CompressedTransport& transport, const CubeMap& env, Kernel kernel) {
    return relight(transport, prepareLight(env, transport.lightFaceRes()), kernel);
}

LayeredImage relightLayers(const CompressedTransport& transport, std::span<const CubeMap> layers,
                           std::vector<std::string> names, Kernel kernel) {
    std::vector<WaveletLight> lights;
    lights.reserve(layers.size());
    for (const CubeMap& m : layers) lights.push_back(prepareLight(m, transport.lightFaceRes()));
    std::vector<const WaveletLight*> ptrs;
    for (const auto& l : lights) ptrs.push_back(&l);
    LayeredImage img(transport.width(), transport.height(), layers.size(), std::move(names));
    std::vector<ImageRgb> out(layers.size());
    relightInto(transport, ptrs, out, kernel);
    for (size_t i = 0; i < out.size(); ++i) img.layer(i) = std::move(out[i]);
    return img;
}

}  // namespace envy
